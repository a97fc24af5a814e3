"""UGV mapping: log-odds occupancy grid, correlative scan matching, grid SLAM front end."""
