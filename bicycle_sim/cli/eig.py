"""``bicycle_sim eig``: eigenvalues of the upright bicycle against speed."""

from bicycle_sim.dynamics import stability


def add_parser(subparsers):
    """Register the verb."""
    return stability.add_eig_parser(subparsers)
