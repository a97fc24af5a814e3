"""Training tools for the robot layer's models: rendered frames from the simulator, datasets
and the digit detector's training (never on the runtime path; ``multibot train perception``)."""
