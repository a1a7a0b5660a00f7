"""Populations of teams and preys: self-play rounds against pools of each other's past rounds
(``selfplay.py``) and shipping a member with the recorded actions its test replays
(``ship.py``)."""
