# PPO with a memory of past observations, for measurements that arrive late or not at all
# (hunting_env.observe.sensing); RL Zoo's layout, as ppo.yml. Version 1: ppo.yml's version 5
# with two changes (docs/training.md, "Teams with memory", has the ablation):
# - obs_history: 4, the pursuer's last four observations as named fields (PAST_1_... to
#   PAST_4_...) beside the present one: 95 values where ppo.yml has 19;
# - each training episode draws its sensing delay from 0-3 control periods and its dropout
#   chance from 0-0.5 (sensing_delay_max, sensing_dropout_max): a quarter of the episodes sense
#   without delay, so the undelayed tasks stay in the mix. Validation plays the named
#   scenarios without the ranges, as the test suite does.
#
#     hunting-env train --hyperparams ppo_memory --seeds 0 1
default: &default
  n_timesteps: 30000000
  stages: []
  policy: MlpPolicy
  n_envs: 4
  env_kwargs:
    obs_version: 1
    terminate_on_capture: true
    capture_bonus: 100.0
    reward_version: 1
    sensing_delay_max: 3
    sensing_dropout_max: 0.5
    obs_history: 4
  tolerance_curriculum: {start_factor: 3.0, until: 10000000}
  mixture:
    n_pursuers: [3, 4, 5, 6]
    prey_mode: [straight, reactive]
    prey_speed: [10.0, 14.0]
  validation: [straight, reactive, reactive_noisy, random, delayed]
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

straight: {<<: *default}
reactive: {<<: *default}
reactive_noisy: {<<: *default}
random: {<<: *default}
mixed: {<<: *default}
delayed: {<<: *default}
