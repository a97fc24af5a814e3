"""MultiBotGPT: command a UAV and a UGV in plain language (Zhao et al., Drones 2024, 8, 728)."""

__version__ = "0.1.0"
