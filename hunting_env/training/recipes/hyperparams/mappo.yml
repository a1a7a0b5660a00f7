# MAPPO in TorchRL (hunting_env/training/backends/torchrl/train.py), in the layout of ppo.yml: a section per scenario,
# `default` the base. The settings follow ppo.yml (version 5) where the two can be alike: the
# same capture bonus and termination, tolerance curriculum, learning-rate schedule, clip range,
# entropy bonus, network and batch in agent-steps. What differs, and why:
# - one team size, 3 (n_pursuers in env_kwargs: the suite's, but for six_pursuers), since the
#   centralised critic's input has one size; the mixture varies the prey's behaviour and speed;
# - n_envs episodes per configuration of the mixture: 4 configurations x 24 episodes x 3
#   pursuers x n_steps 256 = 73,728 agent-steps per update, as ppo.yml's;
default: &default
  n_timesteps: 30000000
  n_envs: 24
  env_kwargs: {obs_version: 1, terminate_on_capture: true, capture_bonus: 100.0, reward_version: 1, n_pursuers: 3}
  tolerance_curriculum: {start_factor: 3.0, until: 10000000}
  mixture:
    prey_mode: [straight, reactive]
    prey_speed: [10.0, 14.0]
  validation: [straight, reactive, reactive_noisy, random]
  # rewards over the running std of the discounted return, as ppo.yml's VecNormalize
  normalize: {norm_reward: true, gamma: 0.99}
  n_steps: 256
  batch_size: 4096
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: {schedule: linear, initial: 3.0e-4, final: 1.5e-5}
  clip_range: 0.2
  ent_coef: 0.005
  vf_coef: 0.5
  max_grad_norm: 0.5
  policy_kwargs: {net_arch: [64, 64], activation_fn: tanh, log_std_init: -0.5}

straight: {<<: *default}
reactive: {<<: *default}
reactive_noisy: {<<: *default}
random: {<<: *default}
mixed: {<<: *default}
fast_prey: {<<: *default}
six_pursuers: {<<: *default, env_kwargs: {obs_version: 1, terminate_on_capture: true, capture_bonus: 100.0, reward_version: 1, n_pursuers: 6}}
