"""OMPL adapter: the compat shim, the state space, the motion validator."""
