"""Operator interfaces (the paper's terminal, §2.1, and its human-study console, §3.2).

- ``multibot`` / ``multibot console``: the prompt (console.py), with the dashboard beside it.
- ``multibot serve``: the web dashboard alone (server.py, static/).

Both drive one ``Session`` (session.py): the simulator in real time (runtime.py), the planner,
the dispatcher, the mission log (events.py), manual control (manual.py) and the trial timer with
its questionnaire (trials.py). The token rule for the dashboard is auth.py.
"""
