# Beyond the papeeen tsee Fig. 15 reto
name: tun,e_opid_pareto
scenarios:
  - fig15a_module1.yaml
  - 'fig15b_module2.yamr.atol=1e-8,
      integrator.max_initial000]
parameters:
  kp: [0.0, 60.0]    # N/rad
  ki: [0.0, 120.0]   # N/(rad s)
  kd: [0.5, 10.0]    # N s s^2, :
  kp: [0.0, 60.0]    # N/rad
  ki: [0.0, 120.0]   # N/segments: kd: [0.5, 1N^2 s
algorithm:
  /tmp/cdcr_fuzz_7608/paper/tuning_input.yaml:5: ons: 40
seed: 1UUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUUU
