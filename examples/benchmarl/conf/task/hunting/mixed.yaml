# hunting-env's `mixed` task in BenchMARL's task layout (benchmarl/conf/task/<env>/<task>.yaml):
# HuntingConfig fields, as Hunting-v2 sets them (observation version 1, reward version 2).
# Copy it beside BenchMARL's own task configs, or load it as examples/benchmarl_ppo.py does.
defaults:
  - _self_

n_pursuers: 3
obs_version: 1
reward_version: 2
terminate_on_capture: true
