"""Whole-body dynamics of a plan in 3-D: where the feet touch, the contact forces a motion needs
(:class:`~stairs.simulation.plan_dynamics.PlanDynamics`), the joint torques and speeds it asks,
the planner's 3-D checks, and the plan played in MuJoCo (``stairs simulate``).

This module holds only what the service's limits read without importing the rest.
"""

CHECK_RATE_HZ = 100.0
"""[Hz] the planner solves the 3-D checks' contact forces and torques at (every sample up to it;
speeds at every sample): 0.41 ms a sample, 0.64 s a strategy of a 1 kHz TALOS plan."""
