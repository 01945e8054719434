$schema: "https://json-schema.org/draft/2020-12/schema"
description: proliferate workflow configuration
type: object
additionalProperties: false
required: [grid]
properties:
  grid:
    type: object
    additionalProperties: false
    required: [shape, aspect, geometry, seeds]
    properties:
      shape:
        type: array
        minItems: 1
        items: {type: string, enum: [rod, ellipse]}
      aspect:
        type: array
        minItems: 1
        items: {type: number, minimum: 0.1, maximum: 20}
      geometry:
        type: array
        minItems: 1
        items: {type: string, enum: [channel, disk]}
      seeds:
        type: array
        minItems: 1
        items: {type: integer, minimum: 0}
  simulation:
    description: keys of `proliferate params`; checked by proliferate.config.validate
    type: object
  analysis:
    type: object
    additionalProperties: false
    properties:
      steady_state_from: {type: number, minimum: 0, description: "time from which frames enter the statistics"}
      centre_band: {type: number, exclusiveMinimum: 0, description: "half-width of the central band of the channel"}
      profile_bins: {type: integer, minimum: 1, description: "bins of the sigma_yy(y) profile"}
      flow_lag: {type: number, exclusiveMinimum: 0, description: "lag tau of the finite-difference velocities in the disk"}
      local_velocity_lag: {type: number, exclusiveMinimum: 0, description: "time between the two frames of the local velocities (paper: 0.1)"}
      local_velocity_neighbours: {type: integer, minimum: 3, description: "nearest neighbours defining the co-moving frame (paper: 20)"}
      overlap_median_bound: {type: number, exclusiveMinimum: 0, description: "stiffness criterion: largest median overlap depth at the centre, in W (MODEL.md: 0.02)"}
      overlap_largest_bound: {type: number, exclusiveMinimum: 0, description: "stiffness criterion: largest overlap depth anywhere, in W"}
  speed_accuracy:
    type: object
    description: "overrides of proliferate.speed_accuracy.DEFAULTS, per study; checked by proliferate.speed_accuracy.settings"
  animation:
    type: object
    additionalProperties: false
    properties:
      runs:
        type: array
        description: "runs to animate, as {shape, geometry, aspect, seed}; default: the first channel and the first disk run of the grid"
        items:
          type: object
          additionalProperties: false
          required: [shape, geometry, aspect, seed]
          properties:
            shape: {type: string, enum: [rod, ellipse]}
            geometry: {type: string, enum: [channel, disk]}
            aspect: {type: number, minimum: 0.1, maximum: 20}
            seed: {type: integer, minimum: 0}
      every: {type: integer, minimum: 1, description: "animate every n-th written frame"}
      fps: {type: integer, minimum: 1, maximum: 60, description: "frames per second of the GIF"}
