name: "a\0b"
robot: dcm-cdcr
duration: 1
