robot: dcm-cdcr
trajectory: {type: path}
controller: {preset: PID}
workspace: {samples: 100000}
ik: {max_iterations: 4294967297}
