"""The one wiring point: which robots a command drives, and the path from a plan to moving them.

Modules
    robots    the registry of robot backends by name (``sim`` built in) and ``open_robots``
    mission   ``run_plan``: a plan carried out by the dispatcher on robots opened for a site
"""
