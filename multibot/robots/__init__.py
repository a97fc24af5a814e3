"""The "Layer of Robot Control": basic control, missions, planning, mapping, perception."""
