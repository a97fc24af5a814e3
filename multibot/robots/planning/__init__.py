"""UGV path planning: Lazy Theta* on the inflated grid, APF local avoidance (Theta*-APF)."""
