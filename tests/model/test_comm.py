"""Communication graphs (``hunting_env.model.comm``): the team terms sum what each pursuer hears,
the law uses nothing it has not heard, and the graph is in the global state."""

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

import hunting_env
from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.baselines import POLICIES
from hunting_env.model.comm import adjacency
from hunting_env.observe.observation import TEAM_ERR_BETA, TEAM_ERR_R

BACKENDS = ["numpy", "numba"]


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("graph", ["ring", "disk"])
def test_the_team_terms_sum_what_each_pursuer_hears(backend, graph):
    cfg = HuntingConfig(n_pursuers=6, comm_graph=graph, comm_radius=40.0, prey_mode="reactive")
    sim = BatchedHunting(cfg, num_envs=12, seed=5, backend=backend)
    sim.reset()
    rng = np.random.default_rng(2)
    for _ in range(30):
        obs = sim.step(rng.uniform(-1, 1, (12, 6, 2))).obs
        heard = adjacency(sim.state.pursuers, cfg)
        meas = sim.measurement
        err_r = np.minimum(meas.rel.r, cfg.obs_distance_clip * cfg.r0) / cfg.r0 - 1.0
        expected_r = (heard * err_r[:, None, :]).sum(-1) / 6
        expected_beta = (heard * meas.err_beta[:, None, :]).sum(-1) / 6 / np.pi
        assert np.allclose(obs[..., TEAM_ERR_R], expected_r, atol=1e-5)
        assert np.allclose(obs[..., TEAM_ERR_BETA], expected_beta, atol=1e-6)
    if graph == "ring":
        ring = heard[0]
        assert ring.sum() == 18 and ring[0, 1] and ring[0, 5] and not ring[0, 3]


def law_action_of_pursuer_0(graph, moved, backend):
    """The cooperative law's action for pursuer 0 at the start, with pursuer 3 (which a ring of
    six does not connect to pursuer 0) placed at ``moved``."""
    start = [[-20.0, 5.0, 0.0, 0.0], [5.0, 25.0, 1.0, 0.0], [15.0, 15.0, 2.0, 0.0]]
    start += [[moved, -30.0, 0.5, 0.0], [-5.0, -25.0, -1.0, 0.0], [-25.0, -10.0, 0.3, 0.0]]
    cfg = HuntingConfig(
        n_pursuers=6,
        comm_graph=graph,
        start="fixed",
        initial_pursuers=tuple(map(tuple, start)),
        initial_prey=(0.0, 0.0, 0.4),
        slot_assignment="fixed",
        prey_mode="straight",  # a reactive prey would hear pursuer 3 for the team
    )
    sim = BatchedHunting(cfg, num_envs=1, seed=0, backend=backend)
    obs = sim.reset()
    obs = sim.step(np.zeros((1, 6, 2))).obs  # a step, on the backend
    return POLICIES["cooperative"](cfg)(obs)[0, 0]


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_ring_law_uses_no_quantity_it_has_not_heard(backend):
    ring = [law_action_of_pursuer_0("ring", x, backend) for x in (20.0, 45.0)]
    everyone = [law_action_of_pursuer_0("all", x, backend) for x in (20.0, 45.0)]
    assert np.array_equal(ring[0], ring[1])  # pursuer 3 unheard: nothing changes
    assert not np.allclose(everyone[0], everyone[1])  # heard by all-to-all: it does


def test_the_graph_is_in_the_global_state():
    env = hunting_env.parallel_env(n_pursuers=5, comm_graph="disk", comm_radius=30.0)
    env.reset(seed=1)
    state = env.state()
    assert env.state_space.shape == state.shape and env.state_space.contains(state)
    graph = state[-25:].reshape(5, 5)
    assert np.array_equal(graph, adjacency(env.sim.state.pursuers, env.config)[0])
    default = hunting_env.parallel_env(n_pursuers=5)
    default.reset(seed=1)
    assert default.state().shape[0] == state.shape[0] - 25


@pytest.mark.parametrize("graph", ["ring", "disk"])
def test_graphs_pass_pettingzoos_checker(graph):
    parallel_api_test(hunting_env.parallel_env(n_pursuers=4, comm_graph=graph), num_cycles=100)


def test_bad_graphs_name_the_field():
    with pytest.raises(ValueError, match="comm_graph"):
        HuntingConfig(comm_graph="star")
    with pytest.raises(ValueError, match="comm_radius"):
        HuntingConfig(comm_graph="disk", comm_radius=0.0)
