// ---------------------------------------------------------------------------------------------
// Part 2 of 5: what a panel computes from its spec and a design (no drawing here)

/** The value of a spec entry that may name a control: {control: name} or a plain value. */
function resolve(entry, design) {
  return entry !== null && typeof entry === "object" && "control" in entry
    ? design[entry.control]
    : entry;
}

/**
 * Parameter values of the vehicle for a design: tables indexed by a control, then controls,
 * then `overrides` ({parameter: value}, e.g. the default car beside a table of designs).
 */
export function parameterValues(spec, design, overrides = null) {
  const vehicle = spec.vehicle;
  const values = vehicle.values.slice();
  for (const [control, table] of Object.entries(spec.tables || {})) {
    const row = design[control];
    vehicle.parameters.forEach((name, p) => {
      if (name in table) values[p] = table[name][row];
    });
  }
  vehicle.parameters.forEach((name, p) => {
    if (name in design) values[p] = design[name];
    if (overrides && name in overrides) values[p] = overrides[name];
  });
  return values;
}

function roadOf(spec, view, design) {
  const name = resolve(view.road, design);
  const road = spec.roads[name];
  const velocity = resolve(view.velocity, design);
  const frequencies = road.wavenumbers.map((n) => n * velocity);
  return { name, road, velocity, frequencies, omega: frequencies.map((f) => TWO_PI * f) };
}

function outputResponses(spec, matrices, velocity, frequencies, outputs, inputs = null) {
  const names = spec.vehicle.outputs;
  const bases = outputs.map((o) => o.base || o.name);
  const rows = bases.map((name) => names.indexOf(name));
  const response = frequencyResponse(matrices, spec.vehicle.input_offsets, velocity,
    frequencies, rows, inputs);
  outputs.forEach((o, r) => {
    if (!o.weighting) return;
    const gain = sectionsGain(spec.weightings[o.weighting], frequencies);
    const re = response.re[r];
    const im = response.im[r];
    for (let h = 0; h < re.length; h++) {
      const t = re[h] * gain.re[h] - im[h] * gain.im[h];
      im[h] = re[h] * gain.im[h] + im[h] * gain.re[h];
      re[h] = t;
    }
  });
  return response;
}

/**
 * The road as the vehicle meets it: one part per road track its inputs run on (the vehicle's
 * `input_tracks`), each with the inputs on that track and the track's amplitudes. A road with
 * one track lies under every input; a car on one track of a two-track road meets that track.
 */
function trackParts(vehicle, road) {
  const tracks = vehicle.input_tracks || vehicle.inputs.map(() => 0);
  if (!road.tracks) return [{ track: 0, inputs: null, re: road.re, im: road.im }];
  const used = [...new Set(tracks)].sort((a, b) => a - b);
  return used.map((t) => ({
    track: t,
    inputs: used.length === 1 ? null : tracks.map((x) => x === t),
    re: road.tracks[t].re,
    im: road.tracks[t].im,
  }));
}

/** Outputs' responses per track part, their steady-state RMS and (on request) histories. */
function roadResponses(spec, view, design, matrices, withHistories) {
  const { road, velocity, frequencies, omega } = roadOf(spec, view, design);
  const parts = trackParts(spec.vehicle, road);
  const responses = parts.map((part) =>
    outputResponses(spec, matrices, velocity, frequencies, view.outputs, part.inputs));
  let steady;
  if (parts.length === 1) {
    steady = responses[0].re.map((re, r) =>
      parsevalRms(re, responses[0].im[r], parts[0].re, parts[0].im));
  } else {
    const pick = (table) => parts.map((s) => parts.map((t) => table[s.track][t.track]));
    steady = spectralRms(responses, { re: pick(road.spectra.re), im: pick(road.spectra.im) });
  }
  if (!withHistories) return { steady, velocity };
  const [t0, dt, count] = view.time;
  let histories = null;
  parts.forEach((part, k) => {
    const h = synthesize(responses[k], part.re, part.im, omega, t0, dt, count);
    if (histories === null) histories = h;
    else histories.forEach((y, r) => { for (let i = 0; i < y.length; i++) y[i] += h[r][i]; });
  });
  return { steady, velocity, histories };
}

/** The road's height h(s) = Re sum a_i exp(j 2 pi n_i s) on the grid s0 + k ds (k < count). */
export function roadHeights(road, s0, ds, count) {
  const omega = road.wavenumbers.map((n) => TWO_PI * n);
  const unit = { re: [new Float64Array(omega.length).fill(1)], im: [new Float64Array(omega.length)] };
  return synthesize(unit, road.re, road.im, omega, s0, ds, count)[0];
}

const ROAD_CACHE = new WeakMap(); // view -> {key, profile}

const COMPUTE = {
  modes(spec, view, design, matrices) {
    const { M, C, K } = matrices;
    const result = { frequencies: naturalFrequencies(M, K) };
    const { shapes } = modeShapes(M, K);
    result.shapes = shapes;
    result.names = view.names
      ? modeNames(M, shapes, spec.vehicle.coordinates, view.names)
      : view.labels.slice();
    if (view.damping) {
      const modes = modeDamping(M, C, K, shapes);
      result.damping = modes.map((m) => m.ratio);
      result.kinds = modes.map((m) => m.kind);
      result.poles = modes.map((m) => m.poles);
    }
    return result;
  },
  response(spec, view, design, matrices) {
    const velocity = resolve(view.velocity, design);
    const response = outputResponses(spec, matrices, velocity, view.frequencies, view.outputs);
    return { magnitude: response.re.map((re, r) => re.map((x, h) => Math.hypot(x, response.im[r][h]))) };
  },
  history(spec, view, design, matrices) {
    const { steady, velocity, histories } = roadResponses(spec, view, design, matrices, true);
    const [t0, dt] = view.time;
    const windowStart = Math.round((view.window - t0) / dt);
    return {
      histories,
      window: histories.map((y) => sampleRms(y, windowStart)),
      steady,
      velocity,
    };
  },
  rms(spec, view, design, matrices) {
    const { steady } = roadResponses(spec, view, design, matrices, false);
    const comfort = view.comfort
      ? comfortBands(spec.comfort_scale, steady[view.outputs.findIndex((o) => o.name === view.comfort)])
      : null;
    return { steady, comfort: comfort && comfort.map((band) => band[2]) };
  },
  schematic(spec, view, design) {
    // the road under the whole drawing over the history's time span (drawing x in metres)
    const history = spec.views[view.history];
    const { name, road, velocity } = roadOf(spec, history, design);
    const key = `${name}@${velocity}`;
    const cached = ROAD_CACHE.get(view);
    if (cached && cached.key === key) return { road: cached.profile, velocity };
    const [t0, dt, count] = history.time;
    const tyre = view.drawing.tyres[0];
    const [x0, x1] = view.drawing.road;
    const ds = 0.02;
    const s0 = velocity * t0 + (x0 - tyre) - ds;
    const length = velocity * dt * (count - 1) + (x1 - x0) + 2 * ds;
    const points = Math.ceil(length / ds) + 1;
    const profile = { s0, ds, heights: roadHeights(road, s0, ds, points) };
    ROAD_CACHE.set(view, { key, profile });
    return { road: profile, velocity };
  },
  front(spec, view, design) {
    return { selected: design[view.control] };
  },
  front3d(spec, view, design) {
    return { selected: design[view.control] };
  },
  profile(spec, view, design) {
    const road = spec.roads[resolve(view.road, design)];
    const factor = view.scale[design[view.scale_control]];
    const velocity = resolve(view.velocity, design);
    const re = road.re.map((a) => a * factor);
    const im = road.im.map((a) => a * factor);
    const [x0, dx, count] = view.distance;
    const ones = new Float64Array(re.length).fill(1);
    const zeros = new Float64Array(re.length);
    return {
      height: roadHeights({ wavenumbers: road.wavenumbers, re, im }, x0, dx, count),
      rms: parsevalRms(ones, zeros, re, im),
      harmonics: re.length,
      band: [Math.min(...road.wavenumbers) * velocity, Math.max(...road.wavenumbers) * velocity],
      velocity,
    };
  },
  lookup(spec, view, design) {
    let index = 0;
    if (view.control !== null) {
      const value = design[view.control];
      const distances = view.positions.map((p) => Math.abs(p - value));
      index = distances.indexOf(Math.min(...distances));
      const span = view.positions[view.positions.length - 1] - view.positions[0] || 1;
      if (distances[index] > 1e-9 * span) {
        throw new Error(`${view.control} = ${value} was not precomputed`);
      }
    }
    return { index, y: view.series[index], readout: view.readouts[index] };
  },
  design(spec, view, design, matrices, values) {
    return { values: view.parameters.map((p) => values[spec.vehicle.parameters.indexOf(p.name)]) };
  },
};

/**
 * Everything the panel shows for a design: {values, views: [result per view]}. `overrides`
 * ({parameter: value}) replace vehicle parameters after the controls (the default car).
 */
export function computePanel(spec, design, overrides = null) {
  const values = spec.vehicle ? parameterValues(spec, design, overrides) : [];
  const matrices = spec.vehicle ? formMatrices(spec.vehicle, values) : null;
  const views = spec.views.map((view) =>
    COMPUTE[view.type](spec, view, design, matrices, values));
  return { values, views };
}
