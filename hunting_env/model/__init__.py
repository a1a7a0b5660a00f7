"""The model (docs/model.md): unicycle dynamics, relative kinematics, formation slots, the prey's
escape laws, the world's contacts, the communication graph, noise, the reward and the numpy
transition. Each part is written once, its numpy form beside its scalar (compiled) twin; nothing
here imports a layer above it.
"""
