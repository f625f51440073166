// The run panels' page side: controls, the Run and Stop buttons, the charts (uPlot), the
// download of the results file. The numerics are the library above (pcg64, nsga2, evaluate, rk,
// runs); a run goes to a Web Worker made from WORKER_SOURCE (a blob), or, where the page may not
// make one, runs here one generation per frame. The theme (readTheme) and following the
// container's width (followContainer) are the chapter panels' (plots.js, in this module too):
// the charts are as wide as the panel's column and drawn in the book's light or dark colours.

const RUN_COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"];
const RUN_FONT = '12px "DejaVu Sans", "Bitstream Vera Sans", Arial, sans-serif';

function element(tag, className, text) {
  const e = document.createElement(tag);
  if (className) e.className = className;
  if (text !== undefined) e.textContent = text;
  return e;
}

/** A number with `digits` decimals, or with -digits significant digits in exponent form. */
function fixed(value, digits) {
  if (!Number.isFinite(value)) return String(value);
  return digits < 0 ? value.toExponential(-digits - 1) : value.toFixed(digits);
}

/** A number as text, its full value in data-value (for the tests). */
function runNumber(value, digits, key, scale = 1) {
  const span = element("span", "suspension-number", fixed(value * scale, digits));
  span.dataset.key = key;
  span.dataset.value = String(value);
  return span;
}

function runAxis(label, log, vertical, theme) {
  return {
    space: vertical ? 26 : 60,
    label,
    font: RUN_FONT,
    labelFont: RUN_FONT,
    stroke: () => theme.ink,
    grid: { stroke: () => theme.grid, width: 1 },
    ticks: { stroke: () => theme.ink, width: 1, size: 4 },
    size: vertical ? 64 : 30,
    labelSize: 18,
    values: (u, splits) => splits.map((v) => {
      if (v == null) return "";
      if (log) {
        const power = Math.round(Math.log10(v));
        if (Math.abs(Math.log10(v) - power) > 1e-9) return "";
        return power >= -3 && power <= 4 ? String(+v.toPrecision(1)) : `1e${power}`;
      }
      return String(+v.toPrecision(6));
    }),
  };
}

/** The width of the panel's charts: its views' column (as the chapter panels' context.width). */
function viewsWidth(views, el) {
  return Math.max(160, Math.floor(views.getBoundingClientRect().width || el.clientWidth || 720));
}

/** A control of spec.controls: a slider, a drop-down list or a box for a whole number. */
function runControl(control, value, onChange) {
  const wrapper = element("div", "suspension-control");
  const id = `suspension-run-${Math.random().toString(36).slice(2)}`;
  const label = element("label", "", control.label);
  label.htmlFor = id;
  wrapper.appendChild(label);
  let input;
  const shown = element("output");
  shown.htmlFor = id;
  if (control.options) {
    input = element("select");
    for (const option of control.options) {
      const o = element("option", "", option);
      o.value = option;
      input.appendChild(o);
    }
  } else {
    input = element("input");
    input.type = control.type === "number" ? "number" : "range";
    input.min = control.min;
    input.max = control.max;
    input.step = control.step;
  }
  input.id = id;
  input.name = control.name;
  input.value = value;
  const read = () => (control.options ? input.value : Number(input.value));
  const show = (v) => {
    if (control.options || control.type === "number") return;
    shown.textContent = `${fixed(v, control.digits || 0)}${control.unit ? " " + control.unit : ""}`;
    input.setAttribute("aria-valuetext", shown.textContent);
  };
  const changed = () => {
    let v = read();
    if (control.type === "number") {
      if (!Number.isInteger(v) || v < control.min || v > control.max) return; // while typing
    }
    show(v);
    onChange(control.name, v);
  };
  input.addEventListener(control.type === "number" ? "change" : "input", changed);
  wrapper.append(input, shown);
  show(value);
  return {
    element: wrapper,
    input,
    set(v) {
      input.value = v;
      show(v);
    },
    enable(on) {
      input.disabled = !on;
      wrapper.classList.toggle("suspension-disabled", !on);
    },
  };
}

/** A scatter chart whose points change: x sorted, the rest drawn by hooks. */
function scatterChart(parent, { title, xlabel, ylabel, width, height, extra, onPick, logy, theme }) {
  let points = { x: new Float64Array([0, 1]), y: new Float64Array([NaN, NaN]) };
  let selected = -1;
  const chart = new uPlot({
    title,
    width,
    height,
    scales: { x: { time: false }, y: { distr: logy ? 3 : 1 } },
    axes: [runAxis(xlabel, false, false, theme), runAxis(ylabel, logy, true, theme)],
    legend: { show: false },
    cursor: { drag: { x: false, y: false }, points: { show: false } },
    series: [{}, { stroke: RUN_COLOURS[0], fill: RUN_COLOURS[0], paths: () => null,
      points: { show: true, size: 6, fill: RUN_COLOURS[0] } }],
    hooks: {
      draw: [(u) => {
        const ctx = u.ctx;
        ctx.save();
        if (extra) extra(u, ctx);
        if (selected >= 0 && selected < points.x.length) {
          ctx.strokeStyle = RUN_COLOURS[3];
          ctx.lineWidth = 2.5 * devicePixelRatio;
          ctx.beginPath();
          ctx.arc(u.valToPos(points.x[selected], "x", true), u.valToPos(points.y[selected], "y", true),
            7 * devicePixelRatio, 0, 2 * Math.PI);
          ctx.stroke();
        }
        ctx.restore();
      }],
    },
  }, [points.x, points.y], parent);
  if (onPick) {
    chart.over.addEventListener("click", () => {
      const { left, top } = chart.cursor;
      let best = -1;
      let distance = 15;
      for (let i = 0; i < points.x.length; i++) {
        const d = Math.hypot(chart.valToPos(points.x[i], "x") - left,
          chart.valToPos(points.y[i], "y") - top);
        if (d < distance) {
          distance = d;
          best = i;
        }
      }
      if (best >= 0) onPick(best);
    });
  }
  return {
    chart,
    set(x, y, ranges) {
      points = { x: Float64Array.from(x), y: Float64Array.from(y) };
      chart.batch(() => {
        chart.setData([points.x, points.y], !ranges);
        if (ranges) {
          chart.setScale("x", { min: ranges.x[0], max: ranges.x[1] });
          chart.setScale("y", { min: ranges.y[0], max: ranges.y[1] });
        }
      });
    },
    select(i) {
      selected = i;
      chart.redraw(false);
    },
  };
}

function lineChart(parent, { title, xlabel, ylabel, width, height, series, logy, theme }) {
  const chart = new uPlot({
    title,
    width,
    height,
    scales: { x: { time: false }, y: { distr: logy ? 3 : 1 } },
    axes: [runAxis(xlabel, false, false, theme), runAxis(ylabel, logy, true, theme)],
    legend: { show: series.length > 1, live: false },
    cursor: { drag: { x: false, y: false }, points: { show: false } },
    series: [{ label: xlabel }, ...series],
  }, [new Float64Array([0, 1]), ...series.map(() => new Float64Array([NaN, NaN]))], parent);
  return chart;
}

function padded(low, high) {
  const span = high - low || Math.abs(high) || 1;
  return [low - 0.05 * span, high + 0.05 * span];
}

const STAR_POINTS = (ctx, x, y, r) => {
  ctx.beginPath();
  for (let k = 0; k < 10; k++) {
    const radius = k % 2 ? r * 0.45 : r;
    const angle = -Math.PI / 2 + (k * Math.PI) / 5;
    ctx.lineTo(x + radius * Math.cos(angle), y + radius * Math.sin(angle));
  }
  ctx.closePath();
  ctx.fill();
};

// ---------------------------------------------------------------------------------------------
// NSGA-II: the suspension (Chapter 7) and the ZDT problems (Chapter 6)

function startWorker(kind, spec, settings, handlers) {
  let worker = null;
  let url = null;
  try {
    url = URL.createObjectURL(new Blob([WORKER_SOURCE], { type: "text/javascript" }));
    worker = new Worker(url);
  } catch (error) {
    worker = null;
  }
  const release = () => {
    if (url) URL.revokeObjectURL(url);
    url = null;
  };
  if (worker) {
    worker.onmessage = (event) => {
      release(); // the worker has loaded its script
      handlers[event.data.type](event.data);
    };
    worker.onerror = (event) => {
      event.preventDefault();
      release();
      handlers.error({ message: event.message || "the worker failed" });
    };
    worker.postMessage({ kind, spec, settings });
    return {
      mode: "worker",
      stop: () => {
        worker.terminate();
        release();
      },
    };
  }
  release();
  // no worker: one generation per frame on the page
  let stopped = false;
  const start = performance.now();
  let run;
  try {
    run = makeRun(kind, spec, settings);
  } catch (error) {
    handlers.error({ message: String(error) });
    return { mode: "slices", stop() {} };
  }
  handlers.start({ info: run.info });
  const slice = () => {
    if (stopped) return;
    try {
      const record = run.summary(run.nsga.step());
      handlers.generation({ record, elapsed: performance.now() - start });
      if (run.nsga.done) handlers.done({ elapsed: performance.now() - start });
      else setTimeout(slice, 0);
    } catch (error) {
      handlers.error({ message: String(error) });
    }
  };
  setTimeout(slice, 0);
  return { mode: "slices", stop: () => { stopped = true; } };
}

function renderRun(model, el, root, spec, controls, settingsOf) {
  const kind = spec.kind;
  const suspension = kind === "nsga2";
  const state = root.suspension;
  const buttons = element("div", "suspension-buttons");
  const run = element("button", "suspension-button suspension-run", "Run");
  run.type = "button";
  const stop = element("button", "suspension-button suspension-stop", "Stop");
  stop.type = "button";
  stop.disabled = true;
  const download = element("button", "suspension-button suspension-download", "Download results.txt");
  download.type = "button";
  download.disabled = true;
  buttons.append(run, stop);
  if (suspension) buttons.append(download);
  root.appendChild(buttons);
  const progress = element("progress", "suspension-progress");
  progress.max = 1;
  progress.value = 0;
  const status = element("p", "suspension-readout");
  status.setAttribute("aria-live", "polite");
  status.textContent = "Press Run to start NSGA-II in this page.";
  root.append(progress, status);
  const command = suspension ? element("p", "suspension-note suspension-command") : null;
  if (command) root.appendChild(command);
  const views = element("div", "suspension-views");
  root.appendChild(views);
  const width = viewsWidth(views, el);
  const theme = state.theme;
  const objectives = suspension ? spec.objectives : null;
  // the front chart: body acceleration against front travel (or f2 against f1)
  let reference = null; // the default car's objectives on the run's road
  const trueFront = suspension ? null : () => spec.problems[state.settings.problem].points;
  const front = scatterChart(views, {
    title: suspension ? "the first front (click a design)" : "the first front and the true front",
    xlabel: suspension ? "RMS front travel (mm)" : "f1",
    ylabel: suspension ? "RMS body acceleration (m/s²)" : "f2",
    width,
    height: 300,
    theme,
    onPick: (i) => pick(i),
    extra: (u, ctx) => {
      if (suspension && reference) {
        ctx.fillStyle = theme.ink; // black on light, light on dark
        STAR_POINTS(ctx, u.valToPos(1000 * reference[1], "x", true),
          u.valToPos(reference[0], "y", true), 9 * devicePixelRatio);
      }
      if (!suspension) {
        ctx.fillStyle = "rgba(128,128,128,0.8)";
        for (const [f1, f2] of trueFront()) {
          ctx.fillRect(u.valToPos(f1, "x", true) - devicePixelRatio,
            u.valToPos(f2, "y", true) - devicePixelRatio, 2 * devicePixelRatio, 2 * devicePixelRatio);
        }
      }
    },
  });
  const legend = element("p", "suspension-note", suspension
    ? "Blue: the designs of the first front (grey ring: breaks the travel limit); red ring: the " +
      "chosen one; black star: the default car on this road."
    : "Blue: the first front of NSGA-II; grey: the true front.");
  views.appendChild(legend);
  const hvChart = lineChart(views, {
    title: "hypervolume of the first front against generations",
    xlabel: "generation",
    ylabel: suspension ? "hypervolume (normalized)" : "hypervolume",
    width,
    height: 200,
    theme,
    series: [{ label: "hypervolume", stroke: RUN_COLOURS[0], width: 1.5 },
      ...(suspension ? [] : [{ label: "true front", stroke: "#888", width: 1, dash: [5, 4] }])],
  });
  const summary = element("p", "suspension-readout");
  summary.setAttribute("aria-live", "polite");
  const chosen = element("p", "suspension-readout");
  views.append(summary);
  // browsing a finished (or stopped) run: its generations and designs
  const browse = element("div", "suspension-controls");
  const generationControl = runControl({ name: "generation", label: "show generation",
    min: 1, max: 1, step: 1, value: 1, digits: 0 }, 1, (name, g) => show(g - 1, 0));
  generationControl.enable(false);
  browse.appendChild(generationControl.element);
  views.append(browse, chosen);

  state.records = [];
  state.info = null;
  state.running = false;
  state.mode = null;
  state.elapsed = null;
  state.shown = { generation: -1, design: -1, order: [] };
  let active = null;

  const orderOf = (record) => {
    const column = suspension ? 1 : 0;
    return record.F.map((f, i) => i).sort((a, b) => record.F[a][column] - record.F[b][column] || a - b);
  };
  const ranges = () => {
    // fixed axes while a run forms, from every generation so far and the default car
    let xs = [];
    let ys = [];
    for (const record of state.records) {
      for (const f of record.F) {
        xs.push(suspension ? 1000 * f[1] : f[0]);
        ys.push(f[0 + (suspension ? 0 : 1)]);
      }
    }
    if (suspension && reference) {
      xs.push(1000 * reference[1]);
      ys.push(reference[0]);
    }
    if (!suspension) {
      for (const [f1, f2] of trueFront()) {
        xs.push(f1);
        ys.push(f2);
      }
    }
    const last = state.records[state.records.length - 1];
    if (last) {
      // frame the latest front and the star (or the true front): early generations lie far out
      if (suspension) {
        xs = last.F.map((f) => 1000 * f[1]).concat(reference ? [1000 * reference[1]] : []);
        ys = last.F.map((f) => f[0]).concat(reference ? [reference[0]] : []);
      } else {
        xs = last.F.map((f) => f[0]).concat(trueFront().map((p) => p[0]));
        ys = last.F.map((f) => f[1]).concat(trueFront().map((p) => p[1]));
      }
    }
    return { x: padded(Math.min(...xs), Math.max(...xs)), y: padded(Math.min(...ys), Math.max(...ys)) };
  };
  const pick = (position) => {
    const g = state.shown.generation;
    if (g < 0) return;
    const record = state.records[g];
    const row = state.shown.order[position];
    state.shown.design = row;
    front.select(position);
    chosen.replaceChildren(`Generation ${record.number}, design ${position + 1} of ${record.F.length}: `);
    if (suspension) {
      spec.variables.forEach((name, j) => {
        chosen.append(j ? ", " : "", `${name} = `, runNumber(record.X[row][j], 0, `design-${name}`),
          ` ${spec.variable_units[j]}`);
      });
      chosen.append("; ");
      objectives.forEach((o, k) => {
        chosen.append(k ? ", " : "", `${o.label} `,
          runNumber(record.F[row][k], o.scale === 1 ? 3 : 2, `chosen-${o.name}`, o.scale), ` ${o.unit}`);
      });
      if (record.violation[row] > 0) {
        chosen.append(`; breaks the travel limit by ${fixed(1000 * record.violation[row], 2)} mm`);
      }
    } else {
      chosen.append("f1 = ", runNumber(record.F[row][0], 4, "chosen-f1"), ", f2 = ",
        runNumber(record.F[row][1], 4, "chosen-f2"));
    }
  };
  const show = (g, position = 0) => {
    const record = state.records[g];
    if (!record) return;
    const order = orderOf(record);
    state.shown = { generation: g, design: -1, order };
    const x = order.map((i) => (suspension ? 1000 * record.F[i][1] : record.F[i][0]));
    const y = order.map((i) => record.F[i][suspension ? 0 : 1]);
    front.set(x, y, ranges());
    pick(Math.min(position, order.length - 1));
  };
  const drawHistory = () => {
    const g = Float64Array.from(state.records, (r) => r.number);
    const hv = Float64Array.from(state.records, (r) => r.hypervolume);
    const data = suspension ? [g, hv]
      : [g, hv, Float64Array.from(g, () => spec.problems[state.settings.problem].hypervolume)];
    hvChart.batch(() => hvChart.setData(data));
  };
  const describe = () => {
    const last = state.records[state.records.length - 1];
    summary.replaceChildren();
    if (!last) return;
    summary.append(`Generation ${last.number}: the first front has `,
      runNumber(last.F.length, 0, "front-size"), ` designs; hypervolume `,
      runNumber(last.hypervolume, 4, "hypervolume"));
    if (suspension) {
      const feasible = last.violation.filter((v) => v <= 0).length;
      summary.append(" (objectives divided by the default car's on this road, up to (2, 2, 2)); " +
        "in the objectives' units ", runNumber(last.hypervolumeSI, 3, "hypervolume-si", 1e6),
        " m/s² mm²");
      if (travelLimit(state.settings) !== null) {
        summary.append(`; ${feasible} of them within the travel limit`);
      }
      const best = Math.min(...last.F.map((f) => f[0]));
      summary.append("; best comfort ", runNumber(best, 3, "best-comfort"), " m/s².");
    } else {
      summary.append(" (the true front's: ",
        runNumber(spec.problems[state.settings.problem].hypervolume, 4, "true-hypervolume"), ").");
    }
  };
  const finish = (words) => {
    state.running = false;
    run.disabled = false;
    stop.disabled = true;
    for (const c of Object.values(controls)) c.enable(true);
    const count = state.records.length;
    if (count) {
      generationControl.input.max = count;
      generationControl.set(count);
      generationControl.enable(true);
      show(count - 1, state.shown.design >= 0 ? 0 : 0);
    }
    download.disabled = count === 0;
    status.textContent = words;
    const last = state.records[count - 1];
    model.set("readout", {
      generations: count,
      complete: state.complete,
      seconds: state.elapsed === null ? null : state.elapsed / 1000,
      front_size: last ? last.F.length : 0,
      hypervolume: last ? last.hypervolume : null,
      F: last ? last.F : [],
      X: last && last.X ? last.X : [],
      violation: last ? last.violation : [],
      mode: state.mode,
    });
    model.save_changes();
    root.dataset.runs = String(Number(root.dataset.runs || 0) + 1);
  };
  const handlers = {
    start({ info }) {
      state.info = info;
      reference = info.reference || null;
    },
    generation({ record, elapsed }) {
      state.records.push(record);
      state.elapsed = elapsed;
      progress.value = record.number / state.settings.generations;
      status.textContent = `Generation ${record.number} of ${state.settings.generations}: ` +
        `${record.nEvaluations} designs evaluated in ${fixed(elapsed / 1000, 2)} s`;
      show(state.records.length - 1);
      drawHistory();
      describe();
    },
    done({ elapsed }) {
      state.elapsed = elapsed;
      state.complete = true;
      active = null;
      const last = state.records[state.records.length - 1];
      finish(`Done: ${state.settings.generations} generations, ${last.nEvaluations} designs ` +
        `evaluated in ${fixed(elapsed / 1000, 2)} s (${state.mode === "worker" ? "in a Web Worker" : "on the page"}).`);
    },
    error({ message }) {
      active = null;
      state.error = message;
      console.warn(message);
      finish(`The run failed: ${message.split("\n")[0]}`);
    },
  };
  const start = () => {
    if (active) return;
    state.settings = settingsOf();
    state.records = [];
    state.complete = false;
    state.error = null;
    state.elapsed = null;
    reference = null;
    state.shown = { generation: -1, design: -1, order: [] };
    state.running = true;
    chosen.replaceChildren();
    summary.replaceChildren();
    generationControl.enable(false);
    run.disabled = true;
    stop.disabled = false;
    download.disabled = true;
    for (const c of Object.values(controls)) c.enable(false);
    progress.value = 0;
    status.textContent = "Starting ...";
    if (command) command.textContent = `The same run on the command line: ${cliCommand(spec, state.settings)}`;
    active = startWorker(kind, spec, state.settings, handlers);
    state.mode = active.mode;
  };
  run.addEventListener("click", start);
  stop.addEventListener("click", () => {
    if (!active) return;
    active.stop();
    active = null;
    state.complete = false;
    finish(`Stopped after generation ${state.records.length} of ${state.settings.generations}.`);
  });
  // the paper's results file (suspension.results), for the suspension's runs
  state.resultsText = () => (suspension ? resultsHeader(spec, state.settings) +
    state.records.map((r) => formatGeneration(r)).join("") : null);
  download.addEventListener("click", () => {
    const url = URL.createObjectURL(new Blob([state.resultsText()], { type: "text/plain" }));
    const a = document.createElement("a");
    a.href = url;
    a.download = "results.txt";
    document.body.appendChild(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 1000);
  });
  state.run = start;
  state.charts = [front.chart, hvChart];
  if (command) command.textContent = `The same run on the command line: ${cliCommand(spec, settingsOf())}`;
  return {
    changed() {
      if (command && !state.running) {
        command.textContent = `The same run on the command line: ${cliCommand(spec, settingsOf())}`;
      }
    },
    dispose() {
      if (active) active.stop();
    },
  };
}

// ---------------------------------------------------------------------------------------------
// Runge-Kutta (Chapter 4)

function renderIntegrator(model, el, root, spec, controls, settingsOf) {
  const state = root.suspension;
  const views = element("div", "suspension-views");
  root.appendChild(views);
  const width = viewsWidth(views, el);
  const theme = state.theme;
  const readout = element("p", "suspension-readout");
  readout.setAttribute("aria-live", "polite");
  views.appendChild(readout);
  const [t0, dt, count] = spec.time;
  const grid = Float64Array.from({ length: count }, (_, k) => t0 + k * dt);
  const response = lineChart(views, {
    title: "the response: body displacement z_s", xlabel: "time (s)", ylabel: "mm", width,
    height: 190, theme,
    series: [{ label: "exact", stroke: "#aaa", width: 3 },
      { label: "this method", stroke: RUN_COLOURS[0], width: 1.2 },
      { label: "front road q1", stroke: RUN_COLOURS[2], width: 1 }],
  });
  const steps = lineChart(views, {
    title: "step size against time", xlabel: "time (s)", ylabel: "h (ms)", width, height: 170,
    logy: true, theme,
    series: [{ label: "accepted", stroke: RUN_COLOURS[0], width: 0, paths: () => null,
      points: { show: true, size: 4, fill: RUN_COLOURS[0] } },
    { label: "rejected", stroke: RUN_COLOURS[3], width: 0, paths: () => null,
      points: { show: true, size: 7, fill: RUN_COLOURS[3] } }],
  });
  const errors = lineChart(views, {
    title: "error against the exact solution: |z_s - z_s,exact|", xlabel: "time (s)",
    ylabel: "m", width, height: 170, logy: true, theme,
    series: [{ label: "error", stroke: RUN_COLOURS[3], width: 1 }],
  });
  state.charts = [response, steps, errors];
  const eigenvalues = PANEL.eigenvalues(spec.A);
  const update = () => {
    const started = performance.now();
    const s = settingsOf();
    const method = spec.methods[s.method];
    const tableau = spec.tableaus[method];
    const road = spec.roads[s.road];
    const adaptive = tableau.E !== null;
    controls.rtol.enable(adaptive);
    controls.atol.enable(adaptive);
    controls.step.enable(!adaptive);
    const fun = linearRoadSystem(spec.A, spec.B, road.road, road.velocity, spec.input_offsets);
    const t1 = grid[count - 1];
    const attempts = [];
    let result;
    let times;
    let zs;
    let failure = null;
    try {
      if (adaptive) {
        result = solveRK45(fun, [t0, t1], road.x0, {
          tableau, rtol: Number(s.rtol), atol: Number(s.atol), maxStep: road.max_step ?? Infinity,
          tEval: grid, callback: (a) => attempts.push([a.t, a.h, a.accepted]),
        });
        times = grid;
        zs = result.y.map((y) => y[0]);
      } else {
        result = solveFixed(fun, [t0, t1], road.x0, Number(s.step) / 1000, tableau);
        times = result.t;
        zs = result.y.map((y) => y[0]);
        for (let i = 0; i < result.steps.length; i++) attempts.push([result.t[i], result.steps[i], true]);
      }
    } catch (error) {
      failure = String(error.message || error);
    }
    // the error where the method's times are the exact solution's samples
    const errorT = [];
    const errorY = [];
    let largest = 0;
    let largestAt = 0;
    if (!failure) {
      times.forEach((t, i) => {
        const k = Math.round((t - t0) / dt);
        if (k < 0 || k >= count || Math.abs(t - grid[k]) > 1e-9 * dt) return;
        const e = Math.abs(zs[i] - road.reference[k]);
        errorT.push(t);
        errorY.push(Math.max(e, 1e-16));
        if (!(e <= largest)) {
          largest = e;
          largestAt = t;
        }
      });
    }
    const roadLine = Float64Array.from(grid, (t) => (road.road ? 1000 * harmonicHeight(road.road, road.velocity * t) : NaN));
    // the response on the reference's grid (fixed steps: at their own times, interpolated)
    const mine = new Float64Array(count).fill(NaN);
    if (!failure) {
      if (adaptive) zs.forEach((z, k) => { mine[k] = 1000 * z; });
      else {
        let j = 0;
        for (let k = 0; k < count; k++) {
          while (j + 1 < times.length && times[j + 1] < grid[k]) j++;
          if (j + 1 >= times.length) break;
          const f = (grid[k] - times[j]) / (times[j + 1] - times[j]);
          mine[k] = 1000 * (zs[j] + f * (zs[j + 1] - zs[j]));
        }
      }
    }
    const clip = (v) => (Math.abs(v) > 1e3 ? Math.sign(v) * 1e3 : v);
    response.batch(() => response.setData([grid, Float64Array.from(road.reference, (z) => 1000 * z),
      mine.map(clip), roadLine]));
    const order = attempts.map((a, i) => i).sort((a, b) => attempts[a][0] - attempts[b][0] || a - b);
    const at = Float64Array.from(order, (i) => attempts[i][0]);
    steps.batch(() => steps.setData([at,
      Float64Array.from(order, (i) => (attempts[i][2] ? 1000 * attempts[i][1] : null)),
      Float64Array.from(order, (i) => (attempts[i][2] ? null : 1000 * attempts[i][1]))]));
    errors.batch(() => errors.setData([Float64Array.from(errorT), Float64Array.from(errorY)]));
    readout.replaceChildren();
    if (failure) {
      readout.append(`${tableau.name}: ${failure}`);
    } else {
      readout.append(`${s.method}: `, runNumber(result.nAccepted, 0, "accepted"), " accepted steps, ",
        runNumber(result.nRejected, 0, "rejected"), " rejected, ",
        runNumber(result.nfev, 0, "nfev"), " evaluations of f; largest error in z_s ",
        runNumber(largest, -2, "largest-error"), " m at t = ",
        runNumber(largestAt, 3, "largest-error-at"), " s");
      if (!adaptive) {
        // one step multiplies each mode by R(h lambda): above 1 in size, the mode grows
        const h = Number(s.step) / 1000;
        const { re, im } = eigenvalues;
        let worst = 0;
        for (let i = 0; i < re.length; i++) {
          worst = Math.max(worst, stabilityFactor(tableau, h * re[i], h * im[i]));
        }
        readout.append("; largest |R(hλ)| over the eigenvalues λ of A ",
          runNumber(worst, 3, "stability"),
          worst > 1 ? " > 1: unstable at this step, the error grows without bound"
            : " ≤ 1: stable at this step");
      }
    }
    state.result = failure ? null : { ...result, largest, attempts };
    state.timings.push(performance.now() - started);
    model.set("readout", failure ? { error: failure } : {
      method: tableau.name, accepted: result.nAccepted, rejected: result.nRejected,
      nfev: result.nfev, largest_error: largest,
    });
    model.save_changes();
    root.dataset.updates = String(Number(root.dataset.updates || 0) + 1);
  };
  update();
  return { changed: update, dispose() {} };
}

// ---------------------------------------------------------------------------------------------

function render({ model, el }) {
  const spec = model.get("spec");
  const root = element("div", "suspension-run-panel");
  root.setAttribute("role", "group");
  root.setAttribute("aria-label", spec.title);
  root.suspension = { spec, timings: [] };
  el.appendChild(root);
  const theme = readTheme(root); // read again once the panel is on the page (relayout)
  root.suspension.theme = theme;
  root.appendChild(element("p", "suspension-title", spec.title));
  if (spec.note) root.appendChild(element("p", "suspension-note", spec.note));
  let settings = { ...model.get("settings") };
  const box = element("div", "suspension-controls");
  root.appendChild(box);
  const controls = {};
  let body = null;
  const onChange = (name, value) => {
    settings = { ...settings, [name]: value };
    root.suspension.settings = settings;
    model.set("settings", settings);
    model.save_changes();
    if (body) body.changed();
  };
  for (const control of spec.controls) {
    controls[control.name] = runControl(control, settings[control.name], onChange);
    box.appendChild(controls[control.name].element);
  }
  root.suspension.settings = settings;
  const settingsOf = () => ({ ...settings });
  body = spec.kind === "rk"
    ? renderIntegrator(model, el, root, spec, controls, settingsOf)
    : renderRun(model, el, root, spec, controls, settingsOf);
  // follow the column's width and the book's theme, as the chapter panels do
  const views = root.querySelector(".suspension-views");
  let lastWidth = viewsWidth(views, el);
  const relayout = () => {
    const charts = root.suspension.charts || [];
    const next = readTheme(root);
    if (JSON.stringify(next) !== JSON.stringify(theme)) {
      Object.assign(theme, next);
      for (const chart of charts) chart.redraw(false, true);
    }
    const width = viewsWidth(views, el);
    if (width === lastWidth) return;
    lastWidth = width;
    for (const chart of charts) chart.setSize({ width, height: chart.height });
  };
  const stopFollowing = followContainer(views, relayout);
  root.suspension.relayout = relayout; // for the tests
  const fromPython = () => {
    const incoming = model.get("settings");
    if (JSON.stringify(incoming) === JSON.stringify(settings)) return;
    settings = { ...incoming };
    root.suspension.settings = settings;
    for (const [name, c] of Object.entries(controls)) c.set(settings[name]);
    body.changed();
  };
  model.on("change:settings", fromPython);
  return () => {
    model.off("change:settings", fromPython);
    stopFollowing();
    body.dispose();
  };
}

export default { render };
