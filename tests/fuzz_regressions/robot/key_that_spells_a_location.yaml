name: pcc-iform
model: {type: pcc, segments:robot.yaml:2: le0.5}
