"""Task handlers (paper "Execution Mission", Figure 7): one class per (robot, task) code."""
