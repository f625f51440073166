// The browser side of the book's live panels (suspension.widgets): generic numerics and drawing.
//
// Everything physical arrives as data from Python: the vehicle's matrices and their derivatives
// in the design parameters (suspension.vehicle.affine_description), the road's complex
// harmonics, the weighting filter's analog sections, the comfort scale. This module only forms
// X(p) = X0 + sum_j (p_j - p0_j) dX_j, solves small complex linear systems per frequency, sums
// harmonics (Parseval RMS, time histories) and solves a small symmetric eigenproblem. uPlot
// (vendored, pinned in package-lock.json) is prepended to this file by Python as `uPlot`.

const TWO_PI = 2 * Math.PI;

// ---------------------------------------------------------------------------------------------
// Numerics (exported for the tests)

/** The matrices of the design `values` (one number per parameter of `vehicle`). */
export function formMatrices(vehicle, values) {
  const out = {};
  for (const key of ["M", "C", "K", "F", "S0", "S1", "S2", "D"]) {
    const base = vehicle[key];
    const derivatives = vehicle["d" + key];
    out[key] = base.map((row, i) =>
      row.map((x0, j) => {
        let x = x0;
        for (let p = 0; p < values.length; p++) {
          const change = values[p] - vehicle.values[p];
          if (change !== 0) x += change * derivatives[p][i][j];
        }
        return x;
      }),
    );
  }
  return out;
}

/** Solve the complex n x n system (Are + j Aim) x = b in place (partial pivoting); x in b. */
export function solveComplex(Are, Aim, bre, bim, n) {
  for (let k = 0; k < n; k++) {
    let pivot = k;
    let best = -1;
    for (let i = k; i < n; i++) {
      const size = Math.hypot(Are[i * n + k], Aim[i * n + k]);
      if (size > best) {
        best = size;
        pivot = i;
      }
    }
    if (pivot !== k) {
      for (let j = 0; j < n; j++) {
        let t = Are[k * n + j];
        Are[k * n + j] = Are[pivot * n + j];
        Are[pivot * n + j] = t;
        t = Aim[k * n + j];
        Aim[k * n + j] = Aim[pivot * n + j];
        Aim[pivot * n + j] = t;
      }
      let t = bre[k];
      bre[k] = bre[pivot];
      bre[pivot] = t;
      t = bim[k];
      bim[k] = bim[pivot];
      bim[pivot] = t;
    }
    const pr = Are[k * n + k];
    const pi = Aim[k * n + k];
    const norm = pr * pr + pi * pi;
    for (let i = k + 1; i < n; i++) {
      const ar = Are[i * n + k];
      const ai = Aim[i * n + k];
      if (ar === 0 && ai === 0) continue;
      const fr = (ar * pr + ai * pi) / norm; // factor = a_ik / a_kk
      const fi = (ai * pr - ar * pi) / norm;
      for (let j = k; j < n; j++) {
        const kr = Are[k * n + j];
        const ki = Aim[k * n + j];
        Are[i * n + j] -= fr * kr - fi * ki;
        Aim[i * n + j] -= fr * ki + fi * kr;
      }
      const br = bre[k];
      const bi = bim[k];
      bre[i] -= fr * br - fi * bi;
      bim[i] -= fr * bi + fi * br;
    }
  }
  for (let k = n - 1; k >= 0; k--) {
    let sr = bre[k];
    let si = bim[k];
    for (let j = k + 1; j < n; j++) {
      const ar = Are[k * n + j];
      const ai = Aim[k * n + j];
      sr -= ar * bre[j] - ai * bim[j];
      si -= ar * bim[j] + ai * bre[j];
    }
    const pr = Are[k * n + k];
    const pi = Aim[k * n + k];
    const norm = pr * pr + pi * pi;
    bre[k] = (sr * pr + si * pi) / norm;
    bim[k] = (si * pr - sr * pi) / norm;
  }
}

/**
 * Complex response of the outputs `rows` (indices into the vehicle's outputs) to a unit road
 * height at the front tyre, at `frequencies` (Hz); input i is delayed by offsets[i] / velocity.
 * Returns {re: [Float64Array per row], im: [...]}.
 */
export function frequencyResponse(matrices, offsets, velocity, frequencies, rows) {
  const { M, C, K, F, S0, S1, S2, D } = matrices;
  const n = M.length;
  const m = F[0].length;
  const H = frequencies.length;
  const re = rows.map(() => new Float64Array(H));
  const im = rows.map(() => new Float64Array(H));
  const Are = new Float64Array(n * n);
  const Aim = new Float64Array(n * n);
  const zr = new Float64Array(n);
  const zi = new Float64Array(n);
  const qr = new Float64Array(m);
  const qi = new Float64Array(m);
  for (let h = 0; h < H; h++) {
    const w = TWO_PI * frequencies[h];
    const w2 = w * w;
    for (let i = 0; i < m; i++) {
      const phase = offsets[i] === 0 ? 0 : (-w * offsets[i]) / velocity;
      qr[i] = Math.cos(phase);
      qi[i] = Math.sin(phase);
    }
    for (let i = 0; i < n; i++) {
      for (let j = 0; j < n; j++) {
        Are[i * n + j] = K[i][j] - w2 * M[i][j];
        Aim[i * n + j] = w * C[i][j];
      }
      let fr = 0;
      let fi = 0;
      for (let k = 0; k < m; k++) {
        fr += F[i][k] * qr[k];
        fi += F[i][k] * qi[k];
      }
      zr[i] = fr;
      zi[i] = fi;
    }
    solveComplex(Are, Aim, zr, zi, n);
    rows.forEach((row, r) => {
      let yr = 0;
      let yi = 0;
      for (let k = 0; k < m; k++) {
        yr += D[row][k] * qr[k];
        yi += D[row][k] * qi[k];
      }
      for (let j = 0; j < n; j++) {
        const gr = S0[row][j] - w2 * S2[row][j];
        const gi = w * S1[row][j];
        yr += gr * zr[j] - gi * zi[j];
        yi += gr * zi[j] + gi * zr[j];
      }
      re[r][h] = yr;
      im[r][h] = yi;
    });
  }
  return { re, im };
}

/** Complex gain of a cascade of analog sections [[num, den], ...] (polynomials in s, rad/s). */
export function sectionsGain(sections, frequencies) {
  const H = frequencies.length;
  const re = new Float64Array(H).fill(1);
  const im = new Float64Array(H);
  const polyval = (coefficients, sr, si) => {
    let vr = 0;
    let vi = 0;
    for (const c of coefficients) {
      const t = vr * sr - vi * si + c;
      vi = vr * si + vi * sr;
      vr = t;
    }
    return [vr, vi];
  };
  for (let h = 0; h < H; h++) {
    const si = TWO_PI * frequencies[h];
    for (const [num, den] of sections) {
      const [nr, ni] = polyval(num, 0, si);
      const [dr, di] = polyval(den, 0, si);
      const norm = dr * dr + di * di;
      const gr = (nr * dr + ni * di) / norm;
      const gi = (ni * dr - nr * di) / norm;
      const t = re[h] * gr - im[h] * gi;
      im[h] = re[h] * gi + im[h] * gr;
      re[h] = t;
    }
  }
  return { re, im };
}

/** Steady-state RMS by Parseval: sqrt(sum_i |Y_i a_i|^2 / 2). */
export function parsevalRms(yre, yim, are, aim) {
  let sum = 0;
  for (let i = 0; i < yre.length; i++) {
    const cr = yre[i] * are[i] - yim[i] * aim[i];
    const ci = yre[i] * aim[i] + yim[i] * are[i];
    sum += cr * cr + ci * ci;
  }
  return Math.sqrt(sum / 2);
}

/**
 * Steady-state time histories y_r(t_k) = Re sum_i Y_ri a_i exp(j w_i t_k) on the uniform grid
 * t_k = t0 + k dt (k < count), for every output r at once. Each harmonic's exp(j w dt) rotation
 * is applied by complex multiplication, re-anchored with cos/sin every 64 samples.
 */
export function synthesize(responses, are, aim, omega, t0, dt, count) {
  const R = responses.re.length;
  const out = Array.from({ length: R }, () => new Float64Array(count));
  const cr = new Float64Array(R);
  const ci = new Float64Array(R);
  for (let i = 0; i < omega.length; i++) {
    for (let r = 0; r < R; r++) {
      const yr = responses.re[r][i];
      const yi = responses.im[r][i];
      cr[r] = yr * are[i] - yi * aim[i];
      ci[r] = yr * aim[i] + yi * are[i];
    }
    const stepR = Math.cos(omega[i] * dt);
    const stepI = Math.sin(omega[i] * dt);
    let er = 0;
    let ei = 0;
    for (let k = 0; k < count; k++) {
      if (k % 64 === 0) {
        const phase = omega[i] * (t0 + k * dt);
        er = Math.cos(phase);
        ei = Math.sin(phase);
      }
      for (let r = 0; r < R; r++) out[r][k] += cr[r] * er - ci[r] * ei;
      const t = er * stepR - ei * stepI;
      ei = er * stepI + ei * stepR;
      er = t;
    }
  }
  return out;
}

/** RMS of the samples of y from index `start` on. */
export function sampleRms(y, start = 0) {
  let sum = 0;
  for (let k = start; k < y.length; k++) sum += y[k] * y[k];
  return Math.sqrt(sum / (y.length - start));
}

/** Eigenvalues of the symmetric matrix A (array of rows), ascending, by cyclic Jacobi. */
export function symmetricEigenvalues(A) {
  const n = A.length;
  const a = A.map((row) => row.slice());
  for (let sweep = 0; sweep < 100; sweep++) {
    let off = 0;
    let diagonal = 0;
    for (let i = 0; i < n; i++) {
      diagonal += a[i][i] * a[i][i];
      for (let j = i + 1; j < n; j++) off += a[i][j] * a[i][j];
    }
    if (off <= 1e-32 * diagonal) break;
    for (let p = 0; p < n; p++) {
      for (let q = p + 1; q < n; q++) {
        if (a[p][q] === 0) continue;
        const theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
        const c = 1 / Math.sqrt(t * t + 1);
        const s = t * c;
        for (let k = 0; k < n; k++) {
          const akp = a[k][p];
          const akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (let k = 0; k < n; k++) {
          const apk = a[p][k];
          const aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
      }
    }
  }
  return a.map((row, i) => row[i]).sort((x, y) => x - y);
}

/** Undamped natural frequencies (Hz) of K v = w^2 M v, M symmetric positive definite. */
export function naturalFrequencies(M, K) {
  const n = M.length;
  const L = M.map((row) => row.map(() => 0)); // Cholesky factor, M = L L^T
  for (let i = 0; i < n; i++) {
    for (let j = 0; j <= i; j++) {
      let s = M[i][j];
      for (let k = 0; k < j; k++) s -= L[i][k] * L[j][k];
      L[i][j] = i === j ? Math.sqrt(s) : s / L[j][j];
    }
  }
  const solveLower = (b) => {
    const x = b.slice();
    for (let i = 0; i < n; i++) {
      for (let k = 0; k < i; k++) x[i] -= L[i][k] * x[k];
      x[i] /= L[i][i];
    }
    return x;
  };
  // A = L^-1 K L^-T: columns of L^-1 K, then the same from the right (A is symmetric).
  const X = K.map((row) => row.slice());
  const columns = [];
  for (let j = 0; j < n; j++) columns.push(solveLower(X.map((row) => row[j])));
  const B = Array.from({ length: n }, (_, i) => columns.map((column) => column[i])); // L^-1 K
  const A = B.map((row) => solveLower(row)); // rows of (L^-1 (L^-1 K)^T)^T = L^-1 K L^-T
  return symmetricEigenvalues(A).map((lambda) => Math.sqrt(Math.max(lambda, 0)) / TWO_PI);
}

/** The bands of a comfort scale [[low, high|null, label], ...] that contain value. */
export function comfortBands(scale, value) {
  return scale.filter(([low, high]) => low <= value && (high === null || value < high));
}

// ---------------------------------------------------------------------------------------------
// What a panel computes from its spec and the current design

const COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"];
const REFERENCE = "#b3b3b3"; // matplotlib's "0.7"

/** The value of a spec entry that may name a control: {control: name} or a plain value. */
function resolve(entry, design) {
  return entry !== null && typeof entry === "object" && "control" in entry
    ? design[entry.control]
    : entry;
}

/** Parameter values of the vehicle for a design: tables indexed by a control, then controls. */
export function parameterValues(spec, design) {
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
  });
  return values;
}

function roadOf(spec, view, design) {
  const road = spec.roads[resolve(view.road, design)];
  const velocity = resolve(view.velocity, design);
  const frequencies = road.wavenumbers.map((n) => n * velocity);
  return { road, velocity, frequencies, omega: frequencies.map((f) => TWO_PI * f) };
}

function outputResponses(spec, matrices, velocity, frequencies, outputs) {
  const names = spec.vehicle.outputs;
  const bases = outputs.map((o) => o.base || o.name);
  const rows = bases.map((name) => names.indexOf(name));
  const response = frequencyResponse(matrices, spec.vehicle.input_offsets, velocity,
    frequencies, rows);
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

const COMPUTE = {
  modes(spec, view, design, matrices) {
    return { frequencies: naturalFrequencies(matrices.M, matrices.K) };
  },
  response(spec, view, design, matrices) {
    const velocity = resolve(view.velocity, design);
    const response = outputResponses(spec, matrices, velocity, view.frequencies, view.outputs);
    return { magnitude: response.re.map((re, r) => re.map((x, h) => Math.hypot(x, response.im[r][h]))) };
  },
  history(spec, view, design, matrices) {
    const { road, velocity, frequencies, omega } = roadOf(spec, view, design);
    const response = outputResponses(spec, matrices, velocity, frequencies, view.outputs);
    const [t0, dt, count] = view.time;
    const histories = synthesize(response, road.re, road.im, omega, t0, dt, count);
    const windowStart = Math.round((view.window - t0) / dt);
    return {
      histories,
      window: histories.map((y) => sampleRms(y, windowStart)),
      steady: response.re.map((re, r) => parsevalRms(re, response.im[r], road.re, road.im)),
    };
  },
  rms(spec, view, design, matrices) {
    const { road, velocity, frequencies } = roadOf(spec, view, design);
    const response = outputResponses(spec, matrices, velocity, frequencies, view.outputs);
    const steady = response.re.map((re, r) => parsevalRms(re, response.im[r], road.re, road.im));
    const comfort = view.comfort
      ? comfortBands(spec.comfort_scale, steady[view.outputs.findIndex((o) => o.name === view.comfort)])
      : null;
    return { steady, comfort: comfort && comfort.map((band) => band[2]) };
  },
  front(spec, view, design) {
    return { selected: design[view.control] };
  },
  profile(spec, view, design) {
    const road = spec.roads[resolve(view.road, design)];
    const factor = view.scale[design[view.scale_control]];
    const velocity = resolve(view.velocity, design);
    const re = road.re.map((a) => a * factor);
    const im = road.im.map((a) => a * factor);
    const omega = road.wavenumbers.map((n) => TWO_PI * n);
    const unit = { re: [new Float64Array(omega.length).fill(1)], im: [new Float64Array(omega.length)] };
    const [x0, dx, count] = view.distance;
    const ones = new Float64Array(omega.length).fill(1);
    const zeros = new Float64Array(omega.length);
    return {
      height: synthesize(unit, re, im, omega, x0, dx, count)[0],
      rms: parsevalRms(ones, zeros, re, im),
      harmonics: omega.length,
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

/** Everything the panel shows for a design: {values, matrices, views: [result per view]}. */
export function computePanel(spec, design) {
  const values = spec.vehicle ? parameterValues(spec, design) : [];
  const matrices = spec.vehicle ? formMatrices(spec.vehicle, values) : null;
  const views = spec.views.map((view) =>
    COMPUTE[view.type](spec, view, design, matrices, values));
  return { values, views };
}

// ---------------------------------------------------------------------------------------------
// Drawing

const FONT = '12px "DejaVu Sans", "Bitstream Vera Sans", Arial, sans-serif';

function format(value, digits) {
  if (!Number.isFinite(value)) return String(value);
  return value.toFixed(digits);
}

/** A number as text, its full-precision SI value in data-value (for the tests). */
function number(value, digits, key, scale = 1) {
  const span = document.createElement("span");
  span.className = "suspension-number";
  span.dataset.key = key;
  span.dataset.value = String(value);
  span.textContent = format(value * scale, digits);
  return span;
}

function axis(label, log, vertical = true) {
  return {
    label,
    font: FONT,
    labelFont: FONT,
    stroke: "#000",
    grid: { stroke: "rgba(0,0,0,0.12)", width: 1 },
    ticks: { stroke: "#000", width: 1, size: 4 },
    space: vertical ? (log ? 30 : 24) : 60,
    size: vertical ? 60 : 30,
    labelSize: 18,
    labelGap: 2,
    // linear axes: enough significant figures for small steps (uPlot's default rounds them)
    ...(log ? {} : { values: (u, splits) => splits.map((v) => (v == null ? "" : String(+v.toPrecision(6)))) }),
  };
}

function makeChart(parent, { title, xlabel, ylabel, logx, logy, series, width, height, registry,
  legend = true }) {
  const options = {
    title,
    width,
    height,
    scales: {
      x: { time: false, distr: logx ? 3 : 1 },
      y: { distr: logy ? 3 : 1, ...(logy ? {} : { auto: true }) },
    },
    axes: [axis(xlabel, logx, false), axis(ylabel, logy)],
    legend: { show: legend && series.length > 1, live: false },
    cursor: { drag: { x: false, y: false }, points: { show: false } },
    series: [{ label: xlabel }, ...series],
  };
  const placeholder = [new Float64Array([1, 2]), ...series.map(() => new Float64Array([1, 1]))];
  const chart = new uPlot(options, placeholder, parent);
  registry.push(chart);
  return chart;
}

function chartWidth(el) {
  return Math.max(360, Math.min(760, (el.clientWidth || 720) - 16));
}

/** The DOM and charts of one view; returns update(result, reference). */
const DRAW = {
  modes(el, spec, view) {
    const p = document.createElement("p");
    p.className = "suspension-readout";
    p.setAttribute("aria-live", "polite");
    el.appendChild(p);
    return (result) => {
      p.replaceChildren("Natural frequencies (undamped): ");
      view.labels.forEach((label, i) => {
        if (i) p.append(", ");
        p.append(`${label} `, number(result.frequencies[i], view.digits[i], `mode-${i}`), " Hz");
      });
    };
  },
  response(el, spec, view, { width, registry }) {
    const charts = view.outputs.map((o, r) =>
      makeChart(el, {
        legend: r === 0,
        title: o.title,
        xlabel: "frequency (Hz)",
        ylabel: o.label,
        logx: view.logx,
        logy: view.logy,
        width,
        registry,
        height: view.height || 200,
        series: [
          ...(view.reference ? [{ label: "default", stroke: REFERENCE, width: 3 }] : []),
          { label: "this design", stroke: COLOURS[0], width: 1.5 },
        ],
      }),
    );
    const x = Float64Array.from(view.frequencies);
    return (result, reference) => {
      charts.forEach((chart, r) => {
        const scale = view.outputs[r].scale || 1;
        const y = result.magnitude[r].map((v) => v * scale);
        const data = reference ? [x, reference.magnitude[r].map((v) => v * scale), y] : [x, y];
        chart.batch(() => chart.setData(data));
      });
    };
  },
  history(el, spec, view, { width, registry }) {
    const [t0, dt, count] = view.time;
    const t = Float64Array.from({ length: count }, (_, k) => t0 + k * dt);
    const charts = view.outputs.map((o, r) => o.hidden ? null :
      makeChart(el, {
        title: o.title,
        xlabel: "time (s)",
        ylabel: o.label,
        width,
        registry,
        height: view.height || 160,
        series: [{ label: o.title, stroke: COLOURS[r % COLOURS.length], width: 1 }],
      }),
    );
    return (result) => {
      charts.forEach((chart, r) => {
        if (!chart) return;
        const scale = view.outputs[r].scale || 1;
        chart.batch(() => chart.setData([t, result.histories[r].map((v) => v * scale)]));
      });
    };
  },
  rms(el, spec, view) {
    const table = document.createElement("table");
    table.className = "suspension-table";
    const caption = table.createCaption();
    caption.textContent = view.caption;
    const head = table.createTHead().insertRow();
    ["", ...view.outputs.map((o) => o.label)].forEach((text) => {
      const th = document.createElement("th");
      th.scope = "col";
      th.textContent = text;
      head.appendChild(th);
    });
    const body = table.createTBody();
    const rows = view.rows.map((row) => {
      const tr = body.insertRow();
      const th = document.createElement("th");
      th.scope = "row";
      th.textContent = row.label;
      tr.appendChild(th);
      return view.outputs.map(() => tr.insertCell());
    });
    const verdict = document.createElement("p");
    verdict.className = "suspension-readout";
    verdict.setAttribute("aria-live", "polite");
    el.append(table, verdict);
    return (result, reference, all) => {
      view.rows.forEach((row, i) => {
        const values = row.source === "steady" ? result.steady : all[row.view].window;
        view.outputs.forEach((o, r) => {
          const index = row.source === "steady" ? r : row.columns[r];
          rows[i][r].replaceChildren(
            number(values[index], o.digits, `${row.source}-${o.name}`, o.scale || 1));
        });
      });
      if (result.comfort) {
        verdict.replaceChildren(`${view.comfort_label}: `);
        const strong = document.createElement("strong");
        strong.className = "suspension-comfort";
        strong.textContent = result.comfort.join(" / ");
        verdict.append(strong, ` (${view.comfort_source})`);
      }
    };
  },
};

const STAR = (ctx, x, y, r) => {
  ctx.beginPath();
  for (let k = 0; k < 10; k++) {
    const radius = k % 2 ? r * 0.45 : r;
    const angle = -Math.PI / 2 + (k * Math.PI) / 5;
    ctx.lineTo(x + radius * Math.cos(angle), y + radius * Math.sin(angle));
  }
  ctx.closePath();
  ctx.fill();
};

DRAW.front = (el, spec, view, { width, registry, select }) => {
  const [x0, y0] = view.default;
  const padded = (low, high) => {
    const span = high - low || Math.abs(high) || 1;
    return [low - 0.05 * span, high + 0.05 * span];
  };
  let selected = 0;
  const x = Float64Array.from(view.x);
  const y = Float64Array.from(view.y);
  const chart = new uPlot({
    title: view.title,
    width,
    height: view.height || 280,
    scales: {
      x: { time: false, range: (u, low, high) => padded(Math.min(low, x0), Math.max(high, x0)) },
      y: { range: (u, low, high) => padded(Math.min(low, y0), Math.max(high, y0)) },
    },
    axes: [axis(view.xlabel, false, false), axis(view.ylabel)],
    legend: { show: false },
    cursor: { drag: { x: false, y: false }, points: { show: false } },
    series: [{}, { stroke: COLOURS[0], fill: COLOURS[0], paths: () => null,
                   points: { show: true, size: 5, fill: COLOURS[0] } }],
    hooks: {
      draw: [(u) => {
        const ctx = u.ctx;
        const px = (value) => u.valToPos(value, "x", true);
        const py = (value) => u.valToPos(value, "y", true);
        ctx.save();
        ctx.fillStyle = "#000";
        STAR(ctx, px(x0), py(y0), 9 * devicePixelRatio);
        ctx.strokeStyle = COLOURS[3];
        ctx.lineWidth = 2.5 * devicePixelRatio;
        ctx.beginPath();
        ctx.arc(px(x[selected]), py(y[selected]), 7 * devicePixelRatio, 0, 2 * Math.PI);
        ctx.stroke();
        ctx.restore();
      }],
    },
  }, [x, y], el);
  registry.push(chart);
  chart.over.addEventListener("click", () => {
    const { left, top } = chart.cursor;
    let best = 0;
    let distance = Infinity;
    for (let i = 0; i < x.length; i++) {
      const d = Math.hypot(chart.valToPos(x[i], "x") - left, chart.valToPos(y[i], "y") - top);
      if (d < distance) {
        distance = d;
        best = i;
      }
    }
    select(view.control, best);
  });
  const legend = document.createElement("p");
  legend.className = "suspension-note";
  legend.textContent = view.legend;
  el.appendChild(legend);
  return (result) => {
    selected = result.selected;
    chart.batch(() => chart.redraw(false));
  };
};

DRAW.profile = (el, spec, view, { width, registry }) => {
  const [x0, dx, count] = view.distance;
  const x = Float64Array.from({ length: count }, (_, k) => x0 + k * dx);
  let velocity = 1;
  const options = {
    width,
    height: view.height || 240,
    scales: { x: { time: false } },
    axes: [
      axis("distance x (m)", false, false),
      axis("height (mm)"),
      { ...axis("time at the front tyre (s)", false, false), side: 0, scale: "x",
        grid: { show: false },
        splits: (u, axisIndex, low, high) => {
          // round times: t = k step, at x = v t
          const span = (high - low) / velocity;
          const step = [0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50].find((s) => span / s <= 10) || 100;
          const out = [];
          for (let t = Math.ceil(low / velocity / step) * step; t * velocity <= high; t += step) {
            out.push(t * velocity);
          }
          return out;
        },
        values: (u, splits) => splits.map((s) => +(s / velocity).toFixed(2)) },
    ],
    legend: { show: false },
    cursor: { drag: { x: false, y: false }, points: { show: false } },
    series: [{}, { stroke: COLOURS[0], width: 0.8 }],
  };
  const chart = new uPlot(options, [x, new Float64Array(count)], el);
  registry.push(chart);
  const p = document.createElement("p");
  p.className = "suspension-readout";
  p.setAttribute("aria-live", "polite");
  el.insertBefore(p, chart.root);
  return (result, reference, all, design) => {
    velocity = result.velocity;
    chart.batch(() => {
      chart.setData([x, result.height.map((h) => 1000 * h)]);
      chart.redraw(false, true);
    });
    p.replaceChildren(`class ${design[view.scale_control]}: `, number(result.harmonics, 0, "harmonics"),
      " harmonics, RMS ", number(result.rms, 1, "rms", 1000), " mm; ",
      number(result.band[0], 2, "band-low"), "-", number(result.band[1], 1, "band-high"),
      ` Hz at ${format(result.velocity, 0)} m/s`);
  };
};

DRAW.lookup = (el, spec, view, { width, registry }) => {
  const chart = makeChart(el, {
    title: view.title, xlabel: view.xlabel, ylabel: view.ylabel, width, registry,
    height: view.height || 200,
    series: [{ label: view.title, stroke: view.colour || COLOURS[0], width: 1.5,
               paths: uPlot.paths.stepped({ align: 1 }) }],
  });
  const p = document.createElement("p");
  p.className = "suspension-readout";
  p.setAttribute("aria-live", "polite");
  el.appendChild(p);
  const x = Float64Array.from(view.x);
  return (result) => {
    chart.batch(() => chart.setData([x, Float64Array.from(result.y)]));
    p.replaceChildren(`${view.title}: `);
    result.readout.forEach(([label, value, digits, unit], i) => {
      if (i) p.append(", ");
      p.append(`${label} `, number(value, digits, `${view.key}-${i}`), unit ? ` ${unit}` : "");
    });
  };
};

DRAW.design = (el, spec, view) => {
  const p = document.createElement("p");
  p.className = "suspension-readout";
  p.setAttribute("aria-live", "polite");
  el.appendChild(p);
  return (result) => {
    p.replaceChildren(`${view.label}: `);
    view.parameters.forEach((parameter, i) => {
      if (i) p.append(", ");
      p.append(`${parameter.label} = `,
        number(result.values[i], parameter.digits || 0, `design-${parameter.name}`),
        ` ${parameter.unit}`);
    });
  };
};

function controlElement(control, design, onChange) {
  const wrapper = document.createElement("div");
  wrapper.className = "suspension-control";
  const id = `suspension-${Math.random().toString(36).slice(2)}`;
  const label = document.createElement("label");
  label.htmlFor = id;
  label.textContent = control.label;
  wrapper.appendChild(label);
  let input;
  const shown = document.createElement("output");
  shown.htmlFor = id;
  if (control.options) {
    input = document.createElement("select");
    for (const option of control.options) {
      const element = document.createElement("option");
      element.value = option;
      element.textContent = option;
      input.appendChild(element);
    }
    input.value = design[control.name];
  } else {
    input = document.createElement("input");
    input.type = "range";
    input.min = control.min;
    input.max = control.max;
    input.step = control.step;
    input.value = design[control.name];
  }
  input.id = id;
  input.name = control.name;
  const read = () => (control.options ? input.value : Number(input.value));
  const show = (value) => {
    const text = control.options
      ? ""
      : control.format
        ? control.format.replace("{}", format(control.scale ? value * control.scale : value,
          control.digits || 0))
        : format(value, control.digits || 0);
    shown.textContent = text;
    if (!control.options) input.setAttribute("aria-valuetext", `${text} ${control.unit || ""}`.trim());
  };
  input.addEventListener("input", () => {
    show(read());
    onChange(control.name, read());
  });
  wrapper.append(input, shown);
  show(design[control.name]);
  return {
    element: wrapper,
    set(value) {
      input.value = value;
      show(value);
    },
  };
}

function render({ model, el }) {
  const spec = model.get("spec");
  const root = document.createElement("div");
  root.className = "suspension-panel";
  root.setAttribute("role", "group");
  root.setAttribute("aria-label", spec.title);
  el.appendChild(root);
  const heading = document.createElement("p");
  heading.className = "suspension-title";
  heading.textContent = spec.title;
  root.appendChild(heading);
  if (spec.note) {
    const note = document.createElement("p");
    note.className = "suspension-note";
    note.textContent = spec.note;
    root.appendChild(note);
  }
  let design = { ...model.get("design") };
  const controlBox = document.createElement("div");
  controlBox.className = "suspension-controls";
  root.appendChild(controlBox);
  const controls = {};
  const state = { spec, timings: [], result: null, updates: 0, charts: [] };
  root.suspension = state; // for the tests and the benchmark
  const update = () => {
    const start = performance.now();
    const result = computePanel(spec, design);
    result.views.forEach((viewResult, i) =>
      updaters[i](viewResult, reference && reference.views[i], result.views, design));
    const readout = {};
    spec.views.forEach((view, i) => {
      const r = result.views[i];
      if (view.type === "modes") readout.natural_frequencies = r.frequencies;
      if (view.type === "rms") {
        readout.rms = Object.fromEntries(view.outputs.map((o, k) => [o.name, r.steady[k]]));
        if (r.comfort) readout.comfort = r.comfort;
      }
    });
    state.timings.push(performance.now() - start);
    state.result = result;
    state.updates += 1;
    root.dataset.updates = String(state.updates);
    model.set("readout", readout);
    model.save_changes();
  };
  const onChange = (name, value) => {
    design = { ...design, [name]: value };
    model.set("design", design);
    model.save_changes();
    update();
  };
  for (const control of spec.controls) {
    controls[control.name] = controlElement(control, design, onChange);
    controlBox.appendChild(controls[control.name].element);
  }
  const width = chartWidth(el);
  const views = document.createElement("div");
  views.className = "suspension-views";
  root.appendChild(views);
  const select = (name, value) => {
    controls[name].set(value);
    onChange(name, value);
  };
  const context = { width, registry: state.charts, select };
  const updaters = spec.views.map((view) => DRAW[view.type](views, spec, view, context));
  const reference = spec.reference ? computePanel(spec, spec.reference) : null;
  update();
  const fromPython = () => {
    const incoming = model.get("design");
    if (JSON.stringify(incoming) === JSON.stringify(design)) return;
    design = { ...incoming };
    for (const [name, control] of Object.entries(controls)) control.set(design[name]);
    update();
  };
  model.on("change:design", fromPython);
  return () => model.off("change:design", fromPython);
}

export default { render };
