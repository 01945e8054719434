"""Every observable of the paper as a function of plain arrays (one frame, or two frames
for velocities); see each module's docstring for the formula it computes."""

from .correlation import damped_oscillation, fit_damped_oscillation, orientation_correlation, pairs_within
from .flow import channel_flow, displacement, match_frames, radial_flow
from .local_velocity import (
    binned_tail_statistics, local_velocity_frame, local_velocity_statistics, neighbourhood_sketch,
    order_binned_sums, viscous_flux,
)
from .order import channel_order, director, nematic_tensor, scalar_order
from .packing import box_packing, particle_areas
from .pairs import folded_angle_deg, pair_angle_histogram, touching_pairs
from .stress import channel_centre_stress, region_stress, stress_profile
from .trajectory import frame_velocities, lagged_pairs

__all__ = [
    "nematic_tensor", "scalar_order", "director", "channel_order",
    "region_stress", "channel_centre_stress", "stress_profile",
    "radial_flow", "channel_flow", "match_frames", "displacement",
    "touching_pairs", "folded_angle_deg", "pair_angle_histogram",
    "orientation_correlation", "pairs_within", "fit_damped_oscillation", "damped_oscillation",
    "box_packing", "particle_areas",
    "local_velocity_frame", "local_velocity_statistics", "viscous_flux", "binned_tail_statistics",
    "neighbourhood_sketch", "order_binned_sums",
    "lagged_pairs", "frame_velocities",
]
