# PPO hyperparameters per scenario, in RL Zoo's layout: a section per scenario name
# (hunting_env.HuntingConfig.from_scenario), with `default` as the base that `<<:` merges in.
# n_envs is the number of episodes stepped together; each has n_pursuers SB3 slots (one shared
# policy acts for every pursuer). env_kwargs are HuntingConfig fields. Version 1.
default: &default
  n_timesteps: 5000000
  policy: MlpPolicy
  n_envs: 32
  normalize: {norm_obs: true, norm_reward: true, gamma: 0.99}
  n_steps: 128
  batch_size: 1024
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 3.0e-4
  clip_range: 0.2
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs: {net_arch: [128, 128], activation_fn: tanh, log_std_init: -0.5}
  env_kwargs: {}

straight: {<<: *default}
reactive: {<<: *default}
reactive_noisy: {<<: *default}
random: {<<: *default}
mixed: {<<: *default}
fast_prey: {<<: *default}
six_pursuers: {<<: *default}
paper_case_a: {<<: *default}
paper_case_b: {<<: *default}
