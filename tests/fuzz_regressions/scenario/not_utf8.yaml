name: ÿþ
robot: dcm-cdcr
duration: 1
