# IPPO with memory (hunting_env/training/backends/torchrl/memory.py): ippo.yml's recipe with a GRU of 64
# cells under the actor's 64 x 64 head, trained on measurements that arrive late or not at all:
# each episode draws its sensing delay from 0-3 control periods and its dropout chance from
# 0-0.5 (hunting_env.observe.sensing), so that a quarter of the episodes sense without delay.
# The loss runs the GRU over sequences of 32 steps, each from the state stored at its first
# step (minibatches of batch_size agent-steps, about): over whole rollouts of 256 steps an
# update took 3x as long (17 s against 6 s a rollout of 73,728 agent-steps). Version 1.
#
#     hunting-env train --backend torchrl --algo ippo --hyperparams ippo_gru --seeds 0 1
default: &default
  n_timesteps: 30000000
  n_envs: 24
  env_kwargs:
    {obs_version: 1, terminate_on_capture: true, capture_bonus: 100.0, reward_version: 1, n_pursuers: 3,
     sensing_delay_max: 3, sensing_dropout_max: 0.5}
  tolerance_curriculum: {start_factor: 3.0, until: 10000000}
  mixture:
    prey_mode: [straight, reactive]
    prey_speed: [10.0, 14.0]
  validation: [straight, reactive, reactive_noisy, random, delayed]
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
  policy_kwargs:
    net_arch: [64, 64]
    activation_fn: tanh
    log_std_init: -0.5
    memory: {cell: gru, hidden_size: 64, sequence_length: 32}

straight: {<<: *default}
reactive: {<<: *default}
mixed: {<<: *default}
