robot: dcm-cdcr
trajectory: {type: path, duration: 1e300, knot_spacing: 1e-300}
controller: {preset: PID}
