# PPO hyperparameters for a team trained against a pool of preys (`hunting-env train --prey POOL`),
# started from a trained team (--init), where the preys control their speed (--set
# prey_action=turn_and_speed): the scripted ones and learned preys that beat earlier teams.
# What differs from ppo.yml: 10 M agent-steps, the curriculum ending at 3 M, 8 episodes per
# configuration, and no prey behaviours in the mixture (the pool is the prey). Measured: it did
# not yet learn to capture a prey that stops (docs/environments/prey.md, "Worst-case capture
# when the prey controls its speed"). A pool gives each episode of a configuration one member,
# so it may have at most n_envs members (training refuses a larger one). Version 1.
default: &default
  n_timesteps: 10000000
  stages: []
  policy: MlpPolicy
  n_envs: 8
  env_kwargs: {obs_version: 1, terminate_on_capture: true, capture_bonus: 100.0, reward_version: 1}
  tolerance_curriculum: {start_factor: 3.0, until: 3000000}
  mixture:
    n_pursuers: [3, 4, 5, 6]
    prey_speed: [10.0, 14.0]
  validation: [straight, reactive, reactive_noisy, random]
  normalize: {norm_obs: false, norm_reward: true, gamma: 0.99}
  n_steps: 256
  batch_size: 4096
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: {schedule: linear, initial: 3.0e-4, final: 1.5e-5}
  clip_range: 0.2
  ent_coef: 0.005
  max_grad_norm: 0.5
  policy_kwargs: {net_arch: [64, 64], activation_fn: tanh, log_std_init: -0.5}

reactive: {<<: *default}
