"""The built-in simulator: arena, quadrotor, differential-drive UGV, LiDAR and cameras."""
