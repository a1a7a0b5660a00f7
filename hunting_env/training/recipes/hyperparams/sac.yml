# SAC hyperparameters per scenario (RL Zoo layout; see ppo.yml). Version 1.
default: &default
  n_timesteps: 500000
  policy: MlpPolicy
  n_envs: 4
  normalize: {norm_obs: true, norm_reward: false}
  learning_rate: 3.0e-4
  buffer_size: 300000
  batch_size: 256
  learning_starts: 5000
  gamma: 0.99
  tau: 0.005
  train_freq: 1
  gradient_steps: 1
  policy_kwargs: {net_arch: [256, 256]}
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
