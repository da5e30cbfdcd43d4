"""Whole-body dynamics of a plan in 3-D: where the feet touch, the contact forces a motion needs
(:class:`~stairs.simulation.plan_dynamics.PlanDynamics`), the joint torques and speeds it asks."""
