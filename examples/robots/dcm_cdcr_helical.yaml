# The DCM-CDCR (examples/robots/dcm_cdcr.yaml) as the cosserat model, with module 1's cables
# on a helical route: their holes turn by 2 degrees a sheet about the backbone, 30 degrees over
# the module, at the straight route's radius d/2 = 23 mm (docs/models.md, "Cable routes").
# Module 2's cables run straight. Pulling cable 1_1 now also twists module 1.
name: dcm-cdcr-helical
model: {type: cosserat}
gravity: [0, 0, -9.81]          # m/s^2 in the base frame (z up, robot upright)

module_defaults:                # shared by every module unless a module overrides a key
  length: 0.090                 # l: backbone length [m]
  mass: 0.02621                 # m: movable mass (sheets + backbone) [kg]
  inertia_x: 1.7570e-7          # I_x: 175.70e-3 kg mm^2 [kg m^2]
  inertia_y: 1.7313e-7          # I_y: 173.13e-3 kg mm^2 [kg m^2]
                                # inertia_z omitted: I_x + I_y (thin-plate rule)
  youngs_modulus: 2.0e11        # E [Pa]
  area_moment: 8.1797e-13       # I_b: 0.81797 mm^4 [m^4]; E I_b = 0.163594 N m^2
  damping: 0.0                  # c: viscous structural damping [N m s/rad]
  cable_distance: 0.046         # d: distance between the two cables of a pair [m]
  bending_stiffness_out: 175.76 # cosserat: E w^3 t / 12 of the 26 x 0.6 mm strip, E = 200 GPa [N m^2]
  torsional_stiffness: 0.14190646153846148  # cosserat: G w t^3 (1 - 0.63 t/w) / 3, G = E / 2.6 [N m^2]
  sheets:                       # the 15 cross-shaped sheets, used by the pcc model (docs/models.md)
    count: 15                   # evenly spaced, the last at the module's tip
    mass: 0.0010125733333333335 # kg: (m - strip) / 15, strip 90 x 26 x 0.6 mm steel at 7850 kg/m^3
    inertia_x: 1.7570e-7        # Table 1's I_x of one sheet [kg m^2]
    inertia_y: 1.7313e-7        # Table 1's I_y of one sheet [kg m^2]
                                # inertia_z omitted: I_x + I_y (thin-plate rule)

modules:                        # base to tip
  - plane_angle_deg: 0          # module 1 bends in the x-z plane
    routes:                     # [x, y] of the hole in each of the 15 sheets [m], backbone frame
      1_1: [[0.022986, 0.0008027],
            [0.022944, 0.0016044],
            [0.022874, 0.0024042],
            [0.0227762, 0.003201],
            [0.0226506, 0.0039939],
            [0.0224974, 0.004782],
            [0.0223168, 0.0055642],
            [0.022109, 0.0063397],
            [0.0218743, 0.0071074],
            [0.0216129, 0.0078665],
            [0.0213252, 0.008616],
            [0.0210115, 0.0093549],
            [0.0206723, 0.0100825],
            [0.0203078, 0.0107978],
            [0.0199186, 0.0115]]
      1_2: [[-0.022986, -0.0008027],
            [-0.022944, -0.0016044],
            [-0.022874, -0.0024042],
            [-0.0227762, -0.003201],
            [-0.0226506, -0.0039939],
            [-0.0224974, -0.004782],
            [-0.0223168, -0.0055642],
            [-0.022109, -0.0063397],
            [-0.0218743, -0.0071074],
            [-0.0216129, -0.0078665],
            [-0.0213252, -0.008616],
            [-0.0210115, -0.0093549],
            [-0.0206723, -0.0100825],
            [-0.0203078, -0.0107978],
            [-0.0199186, -0.0115]]
  - plane_angle_deg: 90         # module 2 bends in the y-z plane of module 1's tip frame
