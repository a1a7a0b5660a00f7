# PPO hyperparameters for a team cloned from the scripted law for a turning prey and trained
# against a pool of preys (`hunting-env train --prey POOL`), where the preys control their speed
# (--set prey_action=turn_and_speed --set prey_obs_version=1): the scripted ones, the shipped
# speed-controlled prey and the best responses to earlier teams (one step of PSRO). What differs
# from ppo_clone.yml: no prey behaviours in the mixture (the pool is the prey) and 16 episodes per
# configuration, so that a pool of up to 16 members plays in full (a pool gives each episode of a
# configuration one member; training refuses a larger pool). The command and what it measured:
# docs/environments/prey.md, "PSRO from the clone". Version 1.
default: &default
  n_timesteps: 10000000
  stages: []
  policy: MlpPolicy
  n_envs: 16
  env_kwargs: {obs_version: 1, terminate_on_capture: true, capture_bonus: 100.0, reward_version: 1}
  clone: {policy: cooperative_feedforward, rounds: 8, steps: 256, epochs: 10}
  mixture:
    n_pursuers: [3, 4, 5, 6]
    prey_speed: [0.0, 3.0, 10.0, 14.0]
  validation: [straight, reactive, reactive_noisy, random]
  normalize: {norm_obs: false, norm_reward: true, gamma: 0.99}
  n_steps: 256
  batch_size: 4096
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: {schedule: linear, initial: 1.0e-4, final: 1.0e-5}
  clip_range: 0.1
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs: {net_arch: [64, 64], activation_fn: tanh, log_std_init: -1.6}

reactive: {<<: *default}
