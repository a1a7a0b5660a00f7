"""The batched core: ``B`` episodes stepped together
(:class:`~hunting_env.core.batched.BatchedHunting`), what a step returns, its compiled step
beside the numpy one, and the checks of what callers pass in.
"""
