// ---------------------------------------------------------------------------------------------
// Part 5 of 5: the controls, the toolbar (pin, reset, hold the axes) and the entry point.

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

function button(text, className) {
  const b = document.createElement("button");
  b.type = "button";
  b.className = `suspension-button ${className}`;
  b.textContent = text;
  return b;
}

/** A pin's label: the controls that differ from the default, or "the default". */
function pinLabel(spec, design) {
  const parts = [];
  for (const c of spec.controls) {
    const value = design[c.name];
    if (value === c.value) continue;
    parts.push(c.options ? `${c.name} ${value}` : `${c.name} ${format(value, c.digits || 0)}`);
  }
  return parts.length ? parts.join(", ") : "the default";
}

/** The vertical line across a history's plots at the animation's time. */
function makeTimeline() {
  const lines = [];
  const timeline = {
    time: null,
    seek: null,
    add(chart) {
      const line = document.createElement("div");
      line.className = "suspension-time-cursor";
      line.hidden = true;
      chart.over.appendChild(line);
      lines.push({ chart, line });
    },
    set(t) {
      timeline.time = t;
      for (const { chart, line } of lines) {
        const left = chart.valToPos(t, "x");
        line.hidden = !Number.isFinite(left);
        line.style.transform = `translateX(${left}px)`;
      }
    },
    refresh() {
      if (timeline.time !== null) timeline.set(timeline.time);
    },
  };
  return timeline;
}

let PANELS = 0;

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
  const defaults = Object.fromEntries(spec.controls.map((c) => [c.name, c.value]));
  const controlBox = document.createElement("div");
  controlBox.className = "suspension-controls";
  root.appendChild(controlBox);
  const controls = {};
  const pins = PINS.map(() => null); // {design, result, label} per slot
  const state = { spec, timings: [], result: null, updates: 0, charts: [], players: [], pins };
  root.suspension = state; // for the tests and the benchmark

  // toolbar: pin the design, reset to the default, hold the axes
  const toolbar = document.createElement("div");
  toolbar.className = "suspension-toolbar";
  const pinButton = button("Pin this design", "suspension-pin");
  pinButton.title = "Overlay this design on the plots (up to three), to compare with others";
  const resetButton = button("Reset to the default", "suspension-reset");
  const holdLabel = document.createElement("label");
  holdLabel.className = "suspension-hold-label";
  const hold = document.createElement("input");
  hold.type = "checkbox";
  hold.className = "suspension-hold";
  holdLabel.append(hold, " Hold the axes");
  toolbar.append(pinButton, resetButton, holdLabel);
  const pinList = document.createElement("ul");
  pinList.className = "suspension-pins";
  pinList.setAttribute("aria-label", "pinned designs");
  const hasCharts = spec.views.some((v) => !["modes", "design", "rms"].includes(v.type));
  if (!hasCharts) holdLabel.hidden = true;
  root.append(toolbar, pinList);

  const views = document.createElement("div");
  views.className = "suspension-views";
  root.appendChild(views);
  const timelines = {};
  const resizers = [];
  const themers = [];
  const context = {
    id: `suspension-panel-${(PANELS += 1)}`,
    theme: readTheme(root),
    charts: state.charts,
    players: state.players,
    hasReference: Boolean(spec.reference),
    width: () => Math.max(160, Math.floor(views.getBoundingClientRect().width || el.clientWidth || 720)),
    timeline(index) {
      if (!timelines[index]) timelines[index] = makeTimeline();
      return timelines[index];
    },
    onResize(fn) { resizers.push(fn); },
    onTheme(fn) { themers.push(fn); },
    select: null,
  };
  state.context = context;

  let referenceKey = null;
  let reference = null;
  const referenceFor = (current) => {
    if (!spec.reference) return null;
    const merged = { ...current, ...spec.reference };
    const key = JSON.stringify(merged);
    if (key !== referenceKey) {
      reference = computePanel(spec, merged, spec.reference_parameters || null);
      referenceKey = key;
    }
    return reference;
  };
  let updaters = [];
  const update = () => {
    const start = performance.now();
    const result = computePanel(spec, design);
    const ref = referenceFor(design);
    const pinned = pins.map((pin) => pin && pin.result);
    result.views.forEach((viewResult, i) =>
      updaters[i](viewResult, ref && ref.views[i], result.views, design,
        pinned.map((p) => p && p.views[i]), { reference: ref, pins: pinned }));
    const readout = {};
    spec.views.forEach((view, i) => {
      const r = result.views[i];
      if (view.type === "modes") {
        readout.natural_frequencies = r.frequencies;
        readout.mode_names = r.names;
        if (r.damping) {
          readout.damping_ratios = r.damping;
          readout.damping_kinds = r.kinds;
        }
      }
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
  const setDesign = (next) => {
    design = { ...next };
    for (const [name, control] of Object.entries(controls)) control.set(design[name]);
    model.set("design", design);
    model.save_changes();
    update();
  };
  context.select = (name, value) => {
    controls[name].set(value);
    onChange(name, value);
  };

  const showPins = () => {
    pinList.replaceChildren();
    pins.forEach((pin, k) => {
      if (!pin) return;
      const item = document.createElement("li");
      item.className = `suspension-pin-item suspension-pin-${k + 1}`;
      const swatch = document.createElement("span");
      swatch.className = "suspension-swatch";
      swatch.style.borderTopColor = PINS[k].colour;
      swatch.setAttribute("aria-hidden", "true");
      const remove = button("×", "suspension-unpin");
      remove.setAttribute("aria-label", `remove pin ${k + 1}`);
      remove.addEventListener("click", () => {
        pins[k] = null;
        showPins();
        update();
      });
      item.append(swatch, `pin ${k + 1}: ${pin.label} `, remove);
      pinList.appendChild(item);
    });
    const full = pins.every(Boolean);
    pinButton.disabled = full;
    pinButton.title = full ? "Three designs are pinned: remove one (×) to pin another"
      : "Overlay this design on the plots (up to three), to compare with others";
    pinList.hidden = !pins.some(Boolean);
  };
  pinButton.addEventListener("click", () => {
    const k = pins.indexOf(null);
    if (k < 0) return;
    pins[k] = { design: { ...design }, result: computePanel(spec, design), label: pinLabel(spec, design) };
    showPins();
    update();
  });
  resetButton.addEventListener("click", () => setDesign(defaults));
  hold.addEventListener("change", () => {
    for (const chart of state.charts) {
      if (hold.checked) {
        chart.suspensionHeld = [chart.scales.y.min, chart.scales.y.max];
      } else {
        delete chart.suspensionHeld;
        chart.setData(chart.data);
      }
    }
  });
  showPins();

  spec.views.forEach((view, i) => { view.index = i; });
  updaters = spec.views.map((view) => DRAW[view.type](views, spec, view, context));
  update();

  // follow the container's width (window resize, rotation, sidebars) and the book's theme
  let lastWidth = context.width();
  const relayout = () => {
    const width = context.width();
    const theme = readTheme(root);
    if (JSON.stringify(theme) !== JSON.stringify(context.theme)) {
      Object.assign(context.theme, theme);
      for (const chart of state.charts) chart.redraw(false, true);
      themers.forEach((fn) => fn());
    }
    if (width === lastWidth) return;
    lastWidth = width;
    for (const chart of state.charts) chart.setSize({ width, height: chart.height });
    resizers.forEach((fn) => fn(width));
    Object.values(timelines).forEach((t) => t.refresh());
  };
  const stopFollowing = followContainer(views, relayout);
  root.suspension.relayout = relayout; // for the tests

  const fromPython = () => {
    const incoming = model.get("design");
    if (JSON.stringify(incoming) === JSON.stringify(design)) return;
    design = { ...incoming };
    for (const [name, control] of Object.entries(controls)) control.set(design[name]);
    update();
  };
  model.on("change:design", fromPython);
  return () => {
    model.off("change:design", fromPython);
    stopFollowing();
    state.players.forEach((player) => player.pause());
  };
}

export default { render };
