// ---------------------------------------------------------------------------------------------
// Part 3 of 5: drawing the views -- charts that follow their container and the book's theme,
// show the values under the cursor, hold their axes on request, and overlay the default design
// (grey) and up to three pinned designs.

const COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"];
const REFERENCE = "#a6a6a6"; // the default design, grey on light and dark backgrounds alike
/** Pinned designs: a colour and a dash pattern each, told apart without colour too. */
const PINS = [
  { colour: "#9467bd", dash: [7, 3], mark: "square" },
  { colour: "#17becf", dash: [2, 2], mark: "diamond" },
  { colour: "#bcbd22", dash: [8, 3, 2, 3], mark: "triangle" },
];
const FONT_FAMILY = '"DejaVu Sans", "Bitstream Vera Sans", Arial, sans-serif';
const FONT = `12px ${FONT_FAMILY}`;

/** The panel's colours, read from its CSS custom properties (light or dark theme). */
function readTheme(element) {
  const style = getComputedStyle(element);
  const read = (name, fallback) => style.getPropertyValue(`--suspension-${name}`).trim() || fallback;
  return {
    ink: read("ink", "#000"),
    muted: read("muted", "#444"),
    bg: read("bg", "#fff"),
    grid: read("grid", "rgba(0,0,0,0.12)"),
    box: read("box", "#ccc"),
    shade: read("shade", "#d9d9d9"),
    dark: read("dark", "0") === "1",
  };
}

/**
 * Follow a panel's container and the book's theme: `onChange` runs on the next animation frame
 * after `observed` changes size (window resize, rotation, sidebars) or the theme changes
 * (pydata-sphinx-theme's html[data-theme], JupyterLab's body[data-jp-theme-*]). Shared by the
 * chapter panels (panel.js) and the run panels (js/run_panel.js). Returns a function that stops.
 */
function followContainer(observed, onChange) {
  let pending = 0;
  const run = () => {
    pending = 0;
    onChange();
  };
  const schedule = () => {
    if (!pending) pending = requestAnimationFrame(run);
  };
  const resizeObserver = new ResizeObserver(schedule);
  resizeObserver.observe(observed);
  const themeObserver = new MutationObserver(schedule);
  themeObserver.observe(document.documentElement, { attributes: true,
    attributeFilter: ["data-theme", "data-mode"] });
  if (document.body) {
    themeObserver.observe(document.body, { attributes: true,
      attributeFilter: ["data-jp-theme-light", "data-jp-theme-name"] });
  }
  return () => {
    resizeObserver.disconnect();
    themeObserver.disconnect();
    if (pending) cancelAnimationFrame(pending);
    pending = 0;
  };
}

function format(value, digits) {
  if (!Number.isFinite(value)) return String(value);
  return value.toFixed(digits);
}

/** Four significant figures, for values under the cursor. */
function significant(value) {
  if (value == null || !Number.isFinite(value)) return "–";
  if (value === 0) return "0";
  const size = Math.abs(value);
  return size >= 1e-3 && size < 1e6 ? String(+value.toPrecision(4)) : value.toExponential(3);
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

function paragraph(className = "suspension-readout", live = true) {
  const p = document.createElement("p");
  p.className = className;
  if (live) p.setAttribute("aria-live", "polite");
  return p;
}

function axis(label, log, vertical, theme) {
  return {
    label,
    font: FONT,
    labelFont: FONT,
    stroke: () => theme.ink,
    grid: { stroke: () => theme.grid, width: 1 },
    ticks: { stroke: () => theme.ink, width: 1, size: 4 },
    space: vertical ? (log ? 30 : 24) : 60,
    // a vertical axis as wide as its longest tick label, so that labels never overlap
    size: vertical ? (u, values, axisIndex, cycle) => {
      const a = u.axes[axisIndex];
      if (cycle > 1 && a._size) return a._size;
      let longest = 0;
      u.ctx.save();
      u.ctx.font = FONT;
      for (const v of values || []) longest = Math.max(longest, u.ctx.measureText(v).width);
      u.ctx.restore();
      return Math.max(40, Math.ceil(longest + 10));
    } : 30,
    labelSize: 18,
    labelGap: 2,
    // linear axes: enough significant figures for small steps (uPlot's default rounds them)
    ...(log ? {} : { values: (u, splits) => splits.map(tickLabel) }),
  };
}

/** A linear axis' tick label: up to six significant figures, powers of ten for tiny steps. */
function tickLabel(v) {
  if (v == null) return "";
  if (v !== 0 && Math.abs(v) < 1e-3) return v.toExponential().replace(/\.?0+e/, "e");
  return String(+v.toPrecision(6));
}

/**
 * The y range of a chart: held (the panel's "hold the axes" box) or from the data -- from 0
 * for densities, by decades for log axes, padded for linear ones.
 */
function yRange(context, { logy, fromZero }) {
  return (u, low, high) => {
    if (u.suspensionHeld) return u.suspensionHeld.slice();
    if (low == null) return [0, 1];
    if (fromZero) return [0, high > 0 ? 1.05 * high : 1];
    return logy ? uPlot.rangeLog(low, high, 10, false) : uPlot.rangeNum(low, high, 0.1, true);
  };
}

/**
 * A line chart of one quantity: the default design (grey, optional), three pin slots (hidden
 * while empty) and the current design. Registered with the panel's context for resizing,
 * theming and holding; returns {chart, set(x, current, reference, pins)}.
 */
function curveChart(parent, context, options) {
  const { title, xlabel, ylabel, logx, logy, colour = COLOURS[0], label = "this design",
    reference = false, height = 200, fromZero = false, paths, xRange, hooks = {}, sync,
    extraAxes = [], width = 1.5 } = options;
  const theme = context.theme;
  const series = [
    { label: xlabel, value: (u, v) => significant(v) },
    ...(reference ? [{ label: "default", stroke: REFERENCE, width: 3, value: (u, v) => significant(v), paths }] : []),
    ...PINS.map((pin, k) => ({ label: `pin ${k + 1}`, stroke: pin.colour, width: 1.5, dash: pin.dash,
      show: false, value: (u, v) => significant(v), paths })),
    { label, stroke: colour, width, value: (u, v) => significant(v), paths },
  ];
  const chart = new uPlot({
    title,
    width: context.width(),
    height,
    scales: {
      x: { time: false, distr: logx ? 3 : 1, range: xRange || ((u, low, high) => [low, high]) },
      y: { distr: logy ? 3 : 1, range: yRange(context, { logy, fromZero }) },
    },
    axes: [axis(xlabel, logx, false, theme), axis(ylabel, logy, true, theme), ...extraAxes],
    legend: { show: true, live: true },
    cursor: { drag: { x: false, y: false }, points: { show: true, size: 6 },
      ...(sync ? { sync: { key: sync } } : {}) },
    series,
    hooks,
  }, [new Float64Array([1, 2]), ...series.slice(1).map(() => new Float64Array([1, 1]))], parent);
  context.charts.push(chart);
  const first = reference ? 2 : 1; // the first pin's series
  const rows = () => chart.root.querySelectorAll(".u-legend .u-series");
  const set = (x, current, referenceData, pins = []) => {
    const data = [x];
    if (reference) data.push(referenceData || current);
    PINS.forEach((_, k) => data.push(pins[k] || current));
    data.push(current);
    chart.batch(() => {
      chart.setData(data);
      PINS.forEach((_, k) => {
        const show = Boolean(pins[k]);
        if (chart.series[first + k].show !== show) chart.setSeries(first + k, { show });
      });
      if (reference && !referenceData && chart.series[1].show) chart.setSeries(1, { show: false });
    });
    // an empty pin slot has no place in the legend
    const legend = rows();
    PINS.forEach((_, k) => {
      const row = legend[first + k];
      if (row) row.classList.toggle("suspension-hidden", !pins[k]);
    });
  };
  return { chart, set };
}

/** A chart's pixel x of value v (CSS pixels, relative to the plotting area). */
const xPixel = (chart, v) => chart.valToPos(v, "x");

function drawMark(ctx, shape, x, y, r) {
  ctx.beginPath();
  if (shape === "square") {
    ctx.rect(x - r, y - r, 2 * r, 2 * r);
  } else if (shape === "diamond") {
    ctx.moveTo(x, y - 1.3 * r);
    ctx.lineTo(x + 1.3 * r, y);
    ctx.lineTo(x, y + 1.3 * r);
    ctx.lineTo(x - 1.3 * r, y);
    ctx.closePath();
  } else {
    ctx.moveTo(x, y - 1.4 * r);
    ctx.lineTo(x + 1.25 * r, y + 0.8 * r);
    ctx.lineTo(x - 1.25 * r, y + 0.8 * r);
    ctx.closePath();
  }
}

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

/** A colour of the viridis map for t in [0, 1]. */
function viridis(t) {
  const stops = [[68, 1, 84], [72, 40, 120], [62, 74, 137], [49, 104, 142], [38, 130, 142],
    [31, 158, 137], [53, 183, 121], [109, 205, 89], [180, 222, 44], [253, 231, 37]];
  const x = Math.max(0, Math.min(1, t)) * (stops.length - 1);
  const i = Math.min(stops.length - 2, Math.floor(x));
  const f = x - i;
  const c = stops[i].map((v, k) => Math.round(v + f * (stops[i + 1][k] - v)));
  return `rgb(${c[0]}, ${c[1]}, ${c[2]})`;
}

/** The DOM and charts of one view; each returns update(result, reference, all, design, pins). */
const DRAW = {
  modes(el, spec, view, context) {
    const p = paragraph();
    el.appendChild(p);
    const pinned = paragraph("suspension-readout suspension-pinned", false);
    el.appendChild(pinned);
    const animation = view.schematic ? modeAnimation(el, spec, view, context) : null;
    const describe = (target, result, prefix) => {
      target.append(prefix ? `${prefix}: ` : "Natural frequencies (undamped): ");
      result.frequencies.forEach((f, i) => {
        if (i) target.append(", ");
        target.append(`${result.names[i]} `, number(f, view.digits[i], `${prefix ? `${prefix.replace(" ", "")}-` : ""}mode-${i}`), " Hz");
      });
      if (!result.damping) return;
      target.append("; damping ratios ζ: ");
      result.damping.forEach((zeta, i) => {
        if (i) target.append(", ");
        target.append(`${result.names[i]} `, number(zeta, view.damping.digits, `${prefix ? `${prefix.replace(" ", "")}-` : ""}zeta-${i}`));
        if (result.kinds[i] === "overdamped") target.append(" (overdamped: two real poles)");
        else if (result.kinds[i] === "real") target.append(" (a real pole)");
      });
    };
    return (result, reference, all, design, pins) => {
      p.replaceChildren();
      describe(p, result, "");
      pinned.replaceChildren();
      pins.forEach((pin, k) => {
        if (!pin) return;
        const line = document.createElement("span");
        line.className = `suspension-pin-line suspension-pin-${k + 1}`;
        describe(line, pin, `pin ${k + 1}`);
        if (pinned.childNodes.length) pinned.append(document.createElement("br"));
        pinned.append(line);
      });
      pinned.hidden = !pins.some(Boolean);
      if (animation) animation(result);
    };
  },
  response(el, spec, view, context) {
    const charts = view.outputs.map((o) =>
      curveChart(el, context, {
        title: o.title,
        xlabel: "frequency (Hz)",
        ylabel: o.label,
        logx: view.logx,
        logy: view.logy,
        height: view.height || 200,
        reference: Boolean(view.reference && context.hasReference),
        sync: `${context.id}-${view.index}`,
      }),
    );
    const x = Float64Array.from(view.frequencies);
    const scaled = (r, result) => result && result.magnitude[r].map((v) => v * (view.outputs[r].scale || 1));
    return (result, reference, all, design, pins) => {
      charts.forEach(({ set }, r) =>
        set(x, scaled(r, result), scaled(r, reference), pins.map((pin) => scaled(r, pin))));
    };
  },
  history(el, spec, view, context) {
    const [t0, dt, count] = view.time;
    const t = Float64Array.from({ length: count }, (_, k) => t0 + k * dt);
    const timeline = context.timeline(view.index);
    const charts = view.outputs.map((o, r) => o.hidden ? null :
      curveChart(el, context, {
        title: o.title,
        xlabel: "time (s)",
        ylabel: o.label,
        height: view.height || 160,
        colour: COLOURS[r % COLOURS.length],
        reference: view.reference !== false && context.hasReference,
        sync: `${context.id}-${view.index}`,
      }),
    );
    charts.forEach((c) => {
      if (!c) return;
      timeline.add(c.chart);
      c.chart.over.addEventListener("click", () => {
        if (!timeline.seek) return;
        const left = c.chart.cursor.left;
        if (left >= 0) timeline.seek(c.chart.posToVal(left, "x"));
      });
    });
    const scaled = (r, result) => result && result.histories[r].map((v) => v * (view.outputs[r].scale || 1));
    return (result, reference, all, design, pins) => {
      charts.forEach((c, r) => {
        if (c) c.set(t, scaled(r, result), scaled(r, reference), pins.map((pin) => scaled(r, pin)));
      });
    };
  },
  rms(el, spec, view, context) {
    const wrap = document.createElement("div");
    wrap.className = "suspension-table-wrap";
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
    const makeRow = (label, className = "") => {
      const tr = body.insertRow();
      if (className) tr.className = className;
      const th = document.createElement("th");
      th.scope = "row";
      th.textContent = label;
      tr.appendChild(th);
      return { tr, cells: view.outputs.map(() => tr.insertCell()) };
    };
    const rows = view.rows.map((row) => makeRow(row.label).cells);
    const referenceRow = context.hasReference && view.reference !== false
      ? makeRow("default car (steady state)", "suspension-reference-row") : null;
    const pinRows = PINS.map((_, k) => makeRow(`pin ${k + 1} (steady state)`, `suspension-pin-row suspension-pin-${k + 1}`));
    const verdict = paragraph();
    wrap.appendChild(table);
    el.append(wrap, verdict);
    const fill = (cells, values, prefix) => view.outputs.forEach((o, r) =>
      cells[r].replaceChildren(number(values[r], o.digits, `${prefix}steady-${o.name}`, o.scale || 1)));
    return (result, reference, all, design, pins) => {
      view.rows.forEach((row, i) => {
        const values = row.source === "steady" ? result.steady : all[row.view].window;
        view.outputs.forEach((o, r) => {
          const index = row.source === "steady" ? r : row.columns[r];
          rows[i][r].replaceChildren(
            number(values[index], o.digits, `${row.source}-${o.name}`, o.scale || 1));
        });
      });
      if (referenceRow && reference) fill(referenceRow.cells, reference.steady, "default-");
      pinRows.forEach((row, k) => {
        row.tr.hidden = !pins[k];
        if (pins[k]) fill(row.cells, pins[k].steady, `pin${k + 1}-`);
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

DRAW.front = (el, spec, view, context) => {
  const theme = context.theme;
  const [x0, y0] = view.default;
  const padded = (low, high) => {
    const span = high - low || Math.abs(high) || 1;
    return [low - 0.05 * span, high + 0.05 * span];
  };
  let selected = 0;
  let hovered = -1;
  let pinned = [];
  const x = Float64Array.from(view.x);
  const y = Float64Array.from(view.y);
  const c = view.colour ? Float64Array.from(view.colour.values) : null;
  const [cLow, cHigh] = c ? [Math.min(...c), Math.max(...c)] : [0, 1];
  // on a dark background the map starts above its darkest purple, so that every dot shows
  const ramp = (t) => viridis(theme.dark ? 0.22 + 0.78 * t : t);
  const colourOf = (i) => (c ? ramp((c[i] - cLow) / (cHigh - cLow || 1)) : COLOURS[0]);
  const held = (u, key, fallback) => u.suspensionHeld && key === "y" ? u.suspensionHeld.slice() : fallback;
  const chart = new uPlot({
    title: view.title,
    width: context.width(),
    height: view.height || 280,
    scales: {
      x: { time: false, range: (u, low, high) => padded(Math.min(low, x0), Math.max(high, x0)) },
      y: { range: (u, low, high) => held(u, "y", padded(Math.min(low, y0), Math.max(high, y0))) },
    },
    axes: [axis(view.xlabel, false, false, theme), axis(view.ylabel, false, true, theme)],
    legend: { show: false },
    cursor: { drag: { x: false, y: false }, points: { show: false } },
    series: [{}, { stroke: COLOURS[0], paths: () => null, points: { show: false } }],
    hooks: {
      draw: [(u) => {
        const ctx = u.ctx;
        const r = devicePixelRatio;
        const px = (value) => u.valToPos(value, "x", true);
        const py = (value) => u.valToPos(value, "y", true);
        ctx.save();
        ctx.lineWidth = 0.6 * r;
        ctx.strokeStyle = theme.dark ? "rgba(255,255,255,0.55)" : "rgba(0,0,0,0.35)";
        for (let i = 0; i < x.length; i++) {
          ctx.fillStyle = colourOf(i);
          ctx.beginPath();
          ctx.arc(px(x[i]), py(y[i]), 3 * r, 0, 2 * Math.PI);
          ctx.fill();
          ctx.stroke();
        }
        pinned.forEach((index, k) => {
          if (index == null) return;
          ctx.strokeStyle = PINS[k].colour;
          ctx.lineWidth = 2 * r;
          drawMark(ctx, PINS[k].mark, px(x[index]), py(y[index]), 6 * r);
          ctx.stroke();
        });
        ctx.fillStyle = theme.ink;
        STAR(ctx, px(x0), py(y0), 9 * r);
        ctx.strokeStyle = COLOURS[3];
        ctx.lineWidth = 2.5 * r;
        ctx.beginPath();
        ctx.arc(px(x[selected]), py(y[selected]), 7 * r, 0, 2 * Math.PI);
        ctx.stroke();
        if (hovered >= 0) {
          ctx.strokeStyle = theme.ink;
          ctx.lineWidth = 1.5 * r;
          ctx.beginPath();
          ctx.arc(px(x[hovered]), py(y[hovered]), 9 * r, 0, 2 * Math.PI);
          ctx.stroke();
        }
        ctx.restore();
      }],
    },
  }, [x, y], el);
  context.charts.push(chart);
  const nearest = (limit = Infinity) => {
    const { left, top } = chart.cursor;
    let best = -1;
    let distance = limit;
    for (let i = 0; i < x.length; i++) {
      const d = Math.hypot(chart.valToPos(x[i], "x") - left, chart.valToPos(y[i], "y") - top);
      if (d < distance) {
        distance = d;
        best = i;
      }
    }
    return best;
  };
  chart.over.addEventListener("click", () => {
    const best = nearest();
    if (best >= 0) context.select(view.control, best);
  });
  const hover = paragraph("suspension-readout suspension-hover");
  const describe = (i) => {
    hover.replaceChildren(`Under the cursor: design ${i}: ${view.xlabel} ${significant(x[i])}, ` +
      `${view.ylabel} ${significant(y[i])}`);
    if (c) hover.append(`, ${view.colour.label} ${significant(c[i])}`);
    hover.append(" (click to choose it)");
  };
  const clearHover = () => {
    hover.textContent = "Point at a design to read its values; click to choose it.";
  };
  clearHover();
  chart.over.addEventListener("mousemove", () => {
    const best = nearest(15);
    if (best !== hovered) {
      hovered = best;
      if (best >= 0) describe(best);
      else clearHover();
      chart.redraw(false, false);
    }
  });
  chart.over.addEventListener("mouseleave", () => {
    hovered = -1;
    clearHover();
    chart.redraw(false, false);
  });
  const legend = paragraph("suspension-note", false);
  legend.textContent = view.legend;
  el.appendChild(legend);
  if (c) {
    const bar = document.createElement("div");
    bar.className = "suspension-colourbar";
    const low = document.createElement("span");
    const digits = view.colour.digits ?? 2;
    low.textContent = `${format(cLow, digits)}`;
    const gradient = document.createElement("span");
    gradient.className = "suspension-ramp";
    gradient.setAttribute("aria-hidden", "true");
    const paintRamp = () => {
      gradient.style.background = `linear-gradient(to right, ${[0, 0.25, 0.5, 0.75, 1].map(ramp).join(", ")})`;
    };
    paintRamp();
    context.onTheme(paintRamp);
    const high = document.createElement("span");
    high.textContent = `${format(cHigh, digits)} ${view.colour.unit}`;
    const text = document.createElement("span");
    text.textContent = `Colour: ${view.colour.label}, `;
    bar.append(text, low, gradient, high);
    el.appendChild(bar);
    if (view.colour.note) {
      const why = paragraph("suspension-note", false);
      why.textContent = view.colour.note;
      el.appendChild(why);
    }
  }
  el.appendChild(hover);
  return (result, reference, all, design, pins) => {
    selected = result.selected;
    pinned = pins.map((pin) => (pin ? pin.selected : null));
    chart.batch(() => chart.redraw(false));
  };
};

DRAW.front3d = (el, spec, view, context) => {
  const theme = context.theme;
  const wrapper = document.createElement("div");
  wrapper.className = "suspension-front3d";
  const caption = document.createElement("p");
  caption.className = "suspension-title suspension-view-title";
  caption.textContent = view.title;
  const canvas = document.createElement("canvas");
  const size = { width: 0, height: 0 };
  let ratio = 1;
  canvas.tabIndex = 0;
  canvas.setAttribute("role", "application");
  canvas.setAttribute("aria-roledescription", "rotatable 3-D scatter plot");
  canvas.setAttribute("aria-label", `${view.title}. ${view.keys}`);
  const readout = paragraph();
  const hover = paragraph("suspension-readout suspension-hover");
  const help = paragraph("suspension-note", false);
  help.textContent = `${view.legend} ${view.keys}`;
  wrapper.append(caption, canvas, help, readout, hover);
  el.appendChild(wrapper);
  const points = view.points;
  const all = [...points, view.default];
  const box = [0, 1, 2].map((k) => {
    const values = all.map((p) => p[k]);
    const low = Math.min(...values);
    const high = Math.max(...values);
    const pad = 0.05 * (high - low || Math.abs(high) || 1);
    return [low - pad, high + pad];
  });
  const state = { azimuth: view.azimuth, elevation: view.elevation, selected: 0, screen: [],
    hovered: -1, pinned: [] };
  wrapper.suspension = state; // for the tests
  const STEP = (5 * Math.PI) / 180;
  const clampElevation = (e) => Math.max(-Math.PI / 2, Math.min(Math.PI / 2, e));
  const ctx = canvas.getContext("2d");
  const toScreen = ([right, up]) => {
    const scale = 0.27 * Math.min(size.width, size.height); // the box's diagonal fits: sqrt 3
    return [size.width / 2 + scale * right, size.height / 2 - scale * up];
  };
  const resize = () => {
    const width = Math.max(200, Math.min(context.width(), 560));
    const height = Math.round(Math.min(view.height || 380, Math.max(240, 0.8 * width)));
    ratio = window.devicePixelRatio || 1;
    if (width === size.width && height === size.height) return false;
    size.width = width;
    size.height = height;
    canvas.width = width * ratio;
    canvas.height = height * ratio;
    canvas.style.width = `${width}px`;
    canvas.style.height = `${height}px`;
    return true;
  };
  const draw = () => {
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    ctx.clearRect(0, 0, size.width, size.height);
    ctx.fillStyle = theme.bg;
    ctx.fillRect(0, 0, size.width, size.height);
    ctx.font = FONT;
    // the box's edges, and the three axes from the low corner with their labels and ranges
    const corners = [];
    for (let c = 0; c < 8; c++) corners.push([0, 1, 2].map((k) => box[k][(c >> k) & 1]));
    const projected = project(corners, box, state.azimuth, state.elevation).map(toScreen);
    ctx.strokeStyle = theme.box;
    ctx.lineWidth = 1;
    for (let c = 0; c < 8; c++) {
      for (let k = 0; k < 3; k++) {
        const d = c | (1 << k);
        if (d === c) continue;
        ctx.beginPath();
        ctx.moveTo(...projected[c]);
        ctx.lineTo(...projected[d]);
        ctx.stroke();
      }
    }
    ctx.strokeStyle = theme.ink;
    ctx.fillStyle = theme.ink;
    view.axes.forEach((label, k) => {
      const end = projected[1 << k];
      ctx.beginPath();
      ctx.moveTo(...projected[0]);
      ctx.lineTo(...end);
      ctx.stroke();
      const text = `${label} (${format(box[k][0], view.digits[k])} to ` +
        `${format(box[k][1], view.digits[k])} ${view.units[k]})`;
      // beyond the axis' far end, clamped into the canvas
      const along = [end[0] - projected[0][0], end[1] - projected[0][1]];
      const length = Math.hypot(...along) || 1;
      const textWidth = ctx.measureText(text).width;
      const tip = [end[0] + (12 * along[0]) / length, end[1] + (12 * along[1]) / length];
      let lx = along[0] < 0 ? tip[0] - textWidth : along[0] > 0.3 * length ? tip[0]
        : tip[0] - textWidth / 2;
      const ly = Math.max(14, Math.min(size.height - 6, tip[1] + 4));
      lx = Math.max(4, Math.min(size.width - 4 - textWidth, lx));
      ctx.textAlign = "left";
      ctx.fillText(text, lx, ly);
    });
    // the designs, far to near
    const seen = project(points, box, state.azimuth, state.elevation);
    state.screen = seen.map(toScreen);
    const order = seen.map((p, i) => i).sort((i, j) => seen[i][2] - seen[j][2]);
    for (const i of order) {
      const [x, y] = state.screen[i];
      const near = (seen[i][2] + 1.8) / 3.6; // lighter far away
      ctx.fillStyle = theme.dark ? "#5fa8e0" : COLOURS[0];
      ctx.globalAlpha = 0.45 + 0.55 * Math.max(0, Math.min(1, near));
      ctx.beginPath();
      ctx.arc(x, y, 3.5, 0, 2 * Math.PI);
      ctx.fill();
    }
    ctx.globalAlpha = 1;
    state.pinned.forEach((index, k) => {
      if (index == null) return;
      ctx.strokeStyle = PINS[k].colour;
      ctx.lineWidth = 2;
      drawMark(ctx, PINS[k].mark, ...state.screen[index], 6);
      ctx.stroke();
    });
    const [sx, sy] = toScreen(project([view.default], box, state.azimuth, state.elevation)[0]);
    ctx.fillStyle = theme.ink;
    STAR(ctx, sx, sy, 9);
    const [cx, cy] = state.screen[state.selected];
    ctx.strokeStyle = COLOURS[3];
    ctx.lineWidth = 2.5;
    ctx.beginPath();
    ctx.arc(cx, cy, 7, 0, 2 * Math.PI);
    ctx.stroke();
    if (state.hovered >= 0) {
      const [hx, hy] = state.screen[state.hovered];
      ctx.strokeStyle = theme.ink;
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      ctx.arc(hx, hy, 9, 0, 2 * Math.PI);
      ctx.stroke();
    }
    const degrees = (a) => Math.round((a * 180) / Math.PI);
    const chosen = points[state.selected];
    readout.replaceChildren(`${view.readout} ${state.selected}: `);
    view.axes.forEach((label, k) => {
      if (k) readout.append(", ");
      readout.append(`${label} `, number(chosen[k], view.digits[k], `front3d-${k}`),
        ` ${view.units[k]}`);
    });
    readout.append(`; seen from azimuth ${degrees(state.azimuth)}°, elevation ` +
      `${degrees(state.elevation)}°.`);
  };
  const describeHover = () => {
    if (state.hovered < 0) {
      hover.textContent = "Point at a design to read its values.";
      return;
    }
    const p = points[state.hovered];
    hover.textContent = `Under the cursor: design ${state.hovered}: ` + view.axes.map((label, k) =>
      `${label} ${format(p[k], view.digits[k])} ${view.units[k]}`).join(", ");
  };
  describeHover();
  const rotate = (dAzimuth, dElevation) => {
    state.azimuth += dAzimuth;
    state.elevation = clampElevation(state.elevation + dElevation);
    draw();
  };
  canvas.addEventListener("keydown", (event) => {
    const moves = { ArrowLeft: [-STEP, 0], ArrowRight: [STEP, 0], ArrowUp: [0, STEP],
      ArrowDown: [0, -STEP] };
    if (event.key in moves) {
      rotate(...moves[event.key]);
    } else if (event.key === "PageUp" || event.key === "PageDown") {
      const next = state.selected + (event.key === "PageUp" ? 1 : -1);
      if (next >= 0 && next < points.length) context.select(view.control, next);
    } else {
      return;
    }
    event.preventDefault();
  });
  const pick = (event, limit) => {
    const bounds = canvas.getBoundingClientRect();
    const x = event.clientX - bounds.left;
    const y = event.clientY - bounds.top;
    let best = -1;
    let distance = limit; // pixels: farther from every design picks nothing
    state.screen.forEach(([px, py], i) => {
      const d = Math.hypot(px - x, py - y);
      if (d < distance) {
        distance = d;
        best = i;
      }
    });
    return best;
  };
  let drag = null;
  canvas.addEventListener("pointerdown", (event) => {
    drag = { x: event.clientX, y: event.clientY, moved: 0 };
    canvas.setPointerCapture(event.pointerId);
  });
  canvas.addEventListener("pointermove", (event) => {
    if (!drag) {
      const best = pick(event, 12);
      if (best !== state.hovered) {
        state.hovered = best;
        describeHover();
        draw();
      }
      return;
    }
    const dx = event.clientX - drag.x;
    const dy = event.clientY - drag.y;
    drag.moved += Math.abs(dx) + Math.abs(dy);
    drag.x = event.clientX;
    drag.y = event.clientY;
    rotate(dx * 0.01, dy * 0.01);
  });
  canvas.addEventListener("pointerleave", () => {
    if (drag || state.hovered < 0) return;
    state.hovered = -1;
    describeHover();
    draw();
  });
  canvas.addEventListener("pointerup", (event) => {
    const wasClick = drag && drag.moved < 4;
    drag = null;
    if (!wasClick) return;
    const best = pick(event, 12);
    if (best >= 0) context.select(view.control, best);
  });
  resize();
  context.onResize(() => { if (resize()) draw(); });
  context.onTheme(draw);
  return (result, reference, all, design, pins) => {
    state.selected = result.selected;
    state.pinned = pins.map((pin) => (pin ? pin.selected : null));
    draw();
  };
};

DRAW.profile = (el, spec, view, context) => {
  const theme = context.theme;
  const [x0, dx, count] = view.distance;
  const x = Float64Array.from({ length: count }, (_, k) => x0 + k * dx);
  let velocity = 1;
  const p = paragraph();
  el.appendChild(p);
  // a second x axis on top: the time at which the front tyre meets x, at the panel's speed
  const timeAxis = { ...axis("time at the front tyre (s)", false, false, theme), side: 0, scale: "x",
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
    values: (u, splits) => splits.map((s) => +(s / velocity).toFixed(2)) };
  const { chart, set } = curveChart(el, context, {
    xlabel: "distance x (m)",
    ylabel: "height (mm)",
    height: view.height || 240,
    label: "this road",
    extraAxes: [timeAxis],
    width: 0.8,
  });
  const mm = (r) => r && r.height.map((h) => 1000 * h);
  return (result, reference, all, design, pins) => {
    velocity = result.velocity;
    set(x, mm(result), null, pins.map(mm));
    chart.redraw(false, true);
    p.replaceChildren(`class ${design[view.scale_control]}: `, number(result.harmonics, 0, "harmonics"),
      " harmonics, RMS ", number(result.rms, 1, "rms", 1000), " mm; ",
      number(result.band[0], 2, "band-low"), "-", number(result.band[1], 1, "band-high"),
      ` Hz at ${format(result.velocity, 0)} m/s`);
  };
};

DRAW.lookup = (el, spec, view, context) => {
  const theme = context.theme;
  const edges = view.x;
  const [low, high] = view.bounds || [edges[0], edges[edges.length - 1]];
  const margin = view.bounds ? 0.05 * (high - low) : 0;
  const { chart, set } = curveChart(el, context, {
    title: view.title,
    xlabel: view.xlabel,
    ylabel: view.ylabel,
    height: view.height || 200,
    colour: view.colour || COLOURS[0],
    label: view.control ? "this setting" : "the draws",
    fromZero: true,
    paths: uPlot.paths.stepped({ align: 1 }),
    xRange: () => [low - margin, high + margin],
    hooks: {
      drawAxes: [(u) => {
        // grey: outside the bounds; dotted: the parents
        const ctx = u.ctx;
        const { top, height } = u.bbox;
        ctx.save();
        ctx.fillStyle = theme.shade;
        if (view.bounds) {
          const a = u.valToPos(low - margin, "x", true);
          const b = u.valToPos(low, "x", true);
          const c = u.valToPos(high, "x", true);
          const d = u.valToPos(high + margin, "x", true);
          ctx.fillRect(a, top, b - a, height);
          ctx.fillRect(c, top, d - c, height);
        }
        ctx.strokeStyle = theme.ink;
        ctx.lineWidth = devicePixelRatio;
        ctx.setLineDash([2 * devicePixelRatio, 3 * devicePixelRatio]);
        for (const m of view.markers || []) {
          const px = u.valToPos(m, "x", true);
          ctx.beginPath();
          ctx.moveTo(px, top);
          ctx.lineTo(px, top + height);
          ctx.stroke();
        }
        ctx.restore();
      }],
    },
  });
  if (view.markers && view.markers.length) {
    const note = paragraph("suspension-note", false);
    note.textContent = `Dotted: ${view.marker_label || "the parents"}` +
      (view.bounds ? "; grey: outside the bounds." : ".");
    el.appendChild(note);
  }
  const p = paragraph();
  el.appendChild(p);
  const x = Float64Array.from(edges);
  return (result, reference, all, design, pins) => {
    set(x, Float64Array.from(result.y), null, pins.map((pin) => pin && Float64Array.from(pin.y)));
    p.replaceChildren(`${view.title}: `);
    result.readout.forEach(([label, value, digits, unit], i) => {
      if (i) p.append(", ");
      p.append(`${label} `, number(value, digits, `${view.key}-${i}`), unit ? ` ${unit}` : "");
    });
  };
};

DRAW.design = (el, spec, view) => {
  const p = paragraph();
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
