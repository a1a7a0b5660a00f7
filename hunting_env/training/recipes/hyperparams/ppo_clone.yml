# PPO hyperparameters for a team whose first policy is the scripted law for a turning prey,
# cloned by DAgger (hunting_env/training/recipes/imitate.py), then trained by PPO on ppo_stopping.yml's
# mixture (preys at 0, 3, 10 and 14 m/s): the law (`cooperative_feedforward`) captures the
# preys that stop and start where every learned team captures none (docs/environments/prey.md,
# "A law for a prey that manoeuvres"). No tolerance curriculum: the clone captures at the
# task's tolerances from the start. The spread starts small (log_std_init -1.6, a standard
# deviation of 0.2 in normalised actions), so that PPO's first rollouts still capture.
# Version 1.
default: &default
  n_timesteps: 10000000
  stages: []
  policy: MlpPolicy
  n_envs: 4
  env_kwargs: {obs_version: 1, terminate_on_capture: true, capture_bonus: 100.0, reward_version: 1}
  clone: {policy: cooperative_feedforward, rounds: 8, steps: 256, epochs: 10}
  mixture:
    n_pursuers: [3, 4, 5, 6]
    prey_mode: [straight, reactive]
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
