"""What the agents observe: the pursuers' observation (versions 0 and 1, the world's fields,
remembered actions), the prey's, the global state for centralised critics, and imperfect sensing.
"""
