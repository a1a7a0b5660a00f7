# PPO hyperparameters for training the prey (`hunting-env train --side prey`), in RL Zoo's layout
# like ppo.yml: a section per scenario name, `default` merged in with `<<:`. The prey is the
# agent prey_0 (prey_mode="agent", set by the trainer) and the pursuers are the team given by
# --pursuers; n_envs episodes are stepped together, one SB3 slot each (the prey's observation
# has 2 + 7 n values, so a mixture may vary the prey's speed but not the team size).
# Version 1.
default: &default
  n_timesteps: 5000000
  stages: []
  policy: MlpPolicy
  n_envs: 64
  # The episodes end at capture and the bonus (-100 for the prey) is paid, as for the pursuers.
  env_kwargs: {obs_version: 1, terminate_on_capture: true, capture_bonus: 100.0, reward_version: 1}
  mixture:
    prey_speed: [10.0, 14.0]
  validation: []
  normalize: {norm_obs: false, norm_reward: true, gamma: 0.99}
  n_steps: 256
  batch_size: 4096
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: {schedule: linear, initial: 3.0e-4, final: 1.5e-5}
  clip_range: 0.2
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs: {net_arch: [64, 64], activation_fn: tanh, log_std_init: -0.5}

reactive: {<<: *default}
mixed: {<<: *default}
straight: {<<: *default}
