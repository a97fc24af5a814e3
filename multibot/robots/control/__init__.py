"""Basic control: safety limits, UGV navigation and path following, UAV offboard control."""
