# PPO hyperparameters for a team that also meets preys that stand still or crawl, started from a
# trained team (--init): ppo.yml (version 5) with the prey speeds 0 and 3 m/s added to its
# mixture, 10 M agent-steps, the curriculum ending at 3 M. Every learned prey that controls its
# speed escapes the ppo.yml teams by stopping, since none of them met a slow prey
# (docs/environments/prey.md, "Worst-case capture when the prey controls its speed"); started
# from SHIPPED_POLICY, this recipe captures the standing reactive prey 94% in 10 M agent-steps.
# It is also the pursuers' recipe of the shipped self-play team against those preys,
# SHIPPED_SELFPLAY_SPEED_TEAM (hunting-env train --side both --hyperparams ppo_stopping).
# Version 1.
default: &default
  n_timesteps: 10000000
  stages: []
  policy: MlpPolicy
  n_envs: 4
  env_kwargs: {obs_version: 1, terminate_on_capture: true, capture_bonus: 100.0, reward_version: 1}
  tolerance_curriculum: {start_factor: 3.0, until: 3000000}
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
  learning_rate: {schedule: linear, initial: 3.0e-4, final: 1.5e-5}
  clip_range: 0.2
  ent_coef: 0.005
  max_grad_norm: 0.5
  policy_kwargs: {net_arch: [64, 64], activation_fn: tanh, log_std_init: -0.5}

reactive: {<<: *default}
