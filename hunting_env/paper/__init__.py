"""The paper's simulation study reproduced: recorded episodes of the scripted laws, figures 3–8
and the Lyapunov functions, the metrics table, and the sweep beyond the paper."""
