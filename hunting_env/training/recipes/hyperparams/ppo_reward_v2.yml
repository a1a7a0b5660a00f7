# PPO hyperparameters per scenario, in RL Zoo's layout: a section per scenario name
# (hunting_env.HuntingConfig.from_scenario), with `default` as the base that `<<:` merges in.
# n_envs is the number of episodes stepped together per configuration; each has n_pursuers SB3
# slots (one shared policy acts for every pursuer). env_kwargs are HuntingConfig fields;
# `mixture` trains over every combination of the listed field values at once; `validation`
# names the scenarios of the periodic evaluation (validation seeds, never the test seeds).
# Version 1: ppo.yml's version 5 on reward version 2 (Hunting-v2) without its tolerance
# curriculum and without version 1's capture bonus of 100 (reward version 2 pays its own
# capture reward): on version 2 the curriculum is no longer needed (docs/training.md,
# "The recipe on reward version 2").
default: &default
  n_timesteps: 30000000
  stages: []
  policy: MlpPolicy
  n_envs: 4
  # Capture ends the episode; reward version 2's capture reward, shaping and costs as they are.
  env_kwargs: {obs_version: 1, terminate_on_capture: true, reward_version: 2}
  mixture:
    n_pursuers: [3, 4, 5, 6]
    prey_mode: [straight, reactive]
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
  # An entropy bonus keeps the action noise up (std 0.23 at 25 M agent-steps against 0.12)
  # until the team has found the capture: seed 1, which versions 4 and the larger-bonus rows
  # left at 66-97% validation and 0-8% with six pursuers, reached 100% by 16.5 M and captures
  # every scenario of the test suite (docs/eval/README.md).
  ent_coef: 0.005
  max_grad_norm: 0.5
  policy_kwargs: {net_arch: [64, 64], activation_fn: tanh, log_std_init: -0.5}

straight: {<<: *default}
reactive: {<<: *default}
reactive_noisy: {<<: *default}
random: {<<: *default}
mixed: {<<: *default}
fast_prey: {<<: *default}
six_pursuers: {<<: *default}
paper_case_a: {<<: *default}
paper_case_b: {<<: *default}
# The real world's scenarios (hunting_env.config.scenarios.WORLD_SCENARIOS): the same recipe, validated
# on the scenario itself; a fixed team size where the scenario has one (the ring of six, the
# mixed team of four).
obstacles: {<<: *default, validation: [obstacles]}
arena: {<<: *default, validation: [arena]}
noisy_sensing: {<<: *default, validation: [noisy_sensing]}
# The delayed measurements with the pursuer's own last 3 actions observed (the delay is 3
# periods: the delayed measurement and the actions since make the observation Markov again).
delayed:
  <<: *default
  env_kwargs: {obs_version: 1, terminate_on_capture: true, reward_version: 2, obs_last_actions: 3}
  validation: [delayed]
ring_comm:
  <<: *default
  mixture: {prey_mode: [straight, reactive], prey_speed: [10.0, 14.0]}
  validation: [ring_comm]
mixed_team:
  <<: *default
  mixture: {prey_mode: [straight, reactive], prey_speed: [10.0, 14.0]}
  validation: [mixed_team]
