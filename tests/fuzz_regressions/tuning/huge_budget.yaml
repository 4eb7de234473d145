scenarios: [fig15a_module1.yaml]
parameters: {kp: [0, 1e308]}
budget: {generations: 99999999999999999999}
threads: -1
