# Configuration of every ftwire service of the composed system (deploy/docker-compose.yml; in
# the image: /etc/ftwire/config/ftwire.yaml). One file, one section per service, the layout
# `ftwire demo` writes. The DDS domain and the discovery server come from the command line
# (--domain, --discovery-server: FTWIRE_DOMAIN and FTWIRE_DISCOVERY_SERVER in the compose file),
# the transports from the Fast DDS profile (FASTRTPS_DEFAULT_PROFILES_FILE).
#
# The world is simulated: ftwire-sim stands in for the arms, the F/T sensor and the motion capture
# (Nitinol 3 mm wire, L = 0.82 m, with gravity; a calibrated sensor: noise, drift and spikes).
dds:
  domain_id: 42
ftwire-sim:
  mode: realtime
  tick: 0.01
  truth_rate_hz: 50
  world:
    seed: 1
    wire: {preset: nitinol-3mm-820}
    truth_points: 41
    sensor: {cross_talk: [[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,0,1]], quadratic: [0, 0, 0, 0, 0, 0]}
    arm: {max_linear_speed: 0.15, max_angular_speed: 1.0, position_noise_std: 0, rotation_noise_std_deg: 0, noise_model: per_command}
ftwire-sensing:
  driver: sim
  pipeline:
    frame: {preset: reference_hardware}
    gravity: {mass_kg: 0.35, cog_m: [0, 0, 0.06]}
    tare: {bias: [0.012, -0.008, 0.004, 0.35, -0.22, 0.6]}
    filter: {type: butterworth2, cutoff_hz: 20, rate_hz: 100}
ftwire-shape:
  points: 41
  nominal: {c: [0.214, 0.278, 0.278], length: 0.82}
  backend: loaded
  line_density_kg_m: 0.045592
  collision: {prediction_filter: {type: butterworth2, cutoff_hz: 20, rate_hz: 100}}
ftwire-identify:
  # In the compose deployment /var/lib/ftwire is the named volume ftwire-state: the identified
  # parameters survive a restart of the container (and `docker-compose down`, but not `down -v`).
  state_file: /var/lib/ftwire/identify-state.json
  estimator: {cost: absolute, gravity: {enabled: true, line_density_kg_m: 0.045592}, noise: {enabled: true}, max_samples: 20}
ftwire-plan:
  # Until ftwire-identify latches its estimate, ftwire-plan plans with these nominal parameters.
  wire_c: [0.214, 0.278, 0.278]
  wire_length: 0.82
  wire_radius: 0.0015
  time_limit: 5
  margin: 0.01
  model: loaded
  line_density_kg_m: 0.045592
  gravity_base: [0, 0, -9.80665]
ftwire-arm: {samples: 10, tolerance: 0.05, waypoint_tolerance: 0.15, model: loaded, line_density_kg_m: 0.045592}
