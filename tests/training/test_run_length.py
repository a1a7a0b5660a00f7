"""How long a run trains: whole rollouts up to the count asked for, and the recipe's stages."""


def test_a_run_stops_at_whole_rollouts_below_the_count_asked_for():
    from hunting_env.training.recipes.hyperparams import whole_rollouts

    assert whole_rollouts(300_000, 73_728) == 294_912  # not 368,640
    assert whole_rollouts(1_000, 73_728) == 73_728  # one rollout at least
    assert whole_rollouts(74_728, 73_728, done=73_728) == 147_456  # what remains, resumed
    assert whole_rollouts(50_000, 73_728, done=73_728) == 73_728  # nothing remains


def test_stages_end_where_the_file_says():
    from hunting_env.training.train import stage_ends

    assert stage_ends([30_000_000], 50_000_000) == [30_000_000, 50_000_000]
    assert stage_ends([30_000_000], 20_000) == [20_000]  # a short run is one stage
    assert stage_ends([], 7) == [7]
