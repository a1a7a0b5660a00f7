# RecurrentPPO (sb3-contrib) hyperparameters per scenario, in RL Zoo's layout (as ppo.yml): a
# section per scenario name, `default` the base that `<<:` merges in. An LSTM actor and critic
# for measurements that arrive late or not at all (hunting_env.observe.sensing).
# Version 2: ppo.yml's version 5 (observation v1, capture bonus, tolerance curriculum, entropy
# bonus) with one LSTM of 64 cells shared by the actor's and the critic's 64 x 64 heads, trained
# on delays and dropouts drawn per episode: half of the 48 configurations draw each episode's
# delay from 0-3 periods and its dropout chance from 0-0.5 (ranges 0 are off), the other half
# sense every measurement at once, so that the undelayed tasks stay in the mix; 8 episodes a
# configuration, sequences of 32 steps, 5 epochs of minibatches of 8,192 (docs/training.md).
# Version 1 learned with minibatches of 26,624 and 3 epochs (6 gradient steps a rollout, where
# ppo.yml takes 90 for 1.4x the samples): 30 M agent-steps in 23-26 min a seed, two side by
# side, but 0% validation on every task at every evaluation for both seeds. With this
# version's 35 steps a rollout, in runs of 10 M (the learning rate decaying over 10 M), seed 0
# validated at 100% on the four undelayed tasks by 8.5 M; the 30 M runs are not yet measured.
default: &default
  n_timesteps: 30000000
  stages: []
  policy: MlpLstmPolicy
  n_envs: 8
  env_kwargs: {obs_version: 1, terminate_on_capture: true, capture_bonus: 100.0, reward_version: 1}
  tolerance_curriculum: {start_factor: 3.0, until: 10000000}
  mixture:
    n_pursuers: [3, 4, 6]
    prey_mode: [straight, reactive]
    prey_speed: [10.0, 14.0]
    sensing_delay_max: [0, 3]
    sensing_dropout_max: [0.0, 0.5]
  validation: [straight, reactive, reactive_noisy, random, delayed]
  normalize: {norm_obs: false, norm_reward: true, gamma: 0.99}
  n_steps: 32
  batch_size: 8192
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: {schedule: linear, initial: 3.0e-4, final: 1.5e-5}
  clip_range: 0.2
  ent_coef: 0.005
  max_grad_norm: 0.5
  policy_kwargs:
    net_arch: [64, 64]
    activation_fn: tanh
    log_std_init: -0.5
    lstm_hidden_size: 64
    n_lstm_layers: 1
    shared_lstm: true
    enable_critic_lstm: false

straight: {<<: *default}
reactive: {<<: *default}
reactive_noisy: {<<: *default}
random: {<<: *default}
delayed: {<<: *default, validation: [delayed]}
