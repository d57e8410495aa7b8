// easement web page: the transition designer.
// The form holds a design spec (the command line's keys); every change posts it to /api/design and
// redraws the curve, its control polygon, the curvature comb, z along the curve and the numbers.
// The spec and the view options live in the URL hash under "design", so a link reopens the design.
// DesignerView is the tab, as AlignmentView is the other one: its form is built by fields.js (every input with
// its live error slot), its errors placed by ErrorBinder, its files and exports by files.js, its charts by
// charts.js.  Its test interface (data-revision, data-errors, ...) is listed in main.js.
import { ApiError, api, serverLimits } from "./api.js";
import { Chart, Tooltip, legend as drawLegend } from "./charts.js";
import { KMH_PER_MS, copyText, extent, fmt, fmtSig, hashValue, html, latestOnly, setHashValue, svg } from "./common.js";
import { ErrorBinder, errorSlot, field, fieldText, labelled, parseNumber, readField } from "./fields.js";
import { ExportButtons, openSpec, saveSpec, say } from "./files.js";
import { initDesignerTwin } from "./designer-twin.js";

const DEFAULT_CASE = "c";
const HANDLE_ARM = 64;  // px: length of the tangent handles


// ------------------------------------------------------------------- form
const CASES = [
  ["", "custom (any consistent set)"], ["a", "a — line to arc, G²"], ["b", "b — G² start, point and tangent at end"],
  ["c", "c — G² Hermite at both ends"], ["d", "d — line to arc, G³"], ["e", "e — line to line, G³"],
];
const END_FIELDS = [  // [key, label, kind, placeholder]
  ["y", "y (m)", "number", "free"], ["angle", "angle (°)", "number", "free"],
  ["radius", "radius (m)", "radius", "free, or inf"],
];
/** Spec paths the server may name that this form shows in another input. */
const ALIASES = {
  "start.curvature": "start.radius", "end.curvature": "end.radius",
  "start.curvature_rate": "start.smooth", "end.curvature_rate": "end.smooth", speed: "speed_kmh",
};

/** Interior knots typed as numbers apart (spaces, commas or semicolons), or the text if one is no number. */
function readKnots(input) {
  const text = input.value.trim();
  if (text === "") return undefined;
  const parts = text.split(/[\s,;]+/).filter(Boolean).map((part) => parseNumber(part));
  return parts.every((v) => typeof v === "number") ? parts : text;
}

// ----------------------------------------------------------------- numbers
function card(title, body, copy = null, wide = false) {
  const heading = html("h2", {}, [title]);
  if (copy) heading.appendChild(html("button", { type: "button", onclick: () => copyText(copy()), title: "Copy as tab-separated text" }, [], "Copy"));
  return html("section", { class: wide ? "card wide" : "card" }, [heading, body]);
}

function table(head, rows, attrs = {}) {
  const t = html("table", attrs, [
    html("thead", {}, [html("tr", {}, head.map((h) => html("th", { scope: "col" }, [], h)))]),
    html("tbody", {}, rows.map((r) => html("tr", {}, r.map((c) => (c instanceof Node ? html("td", {}, [c]) : html("td", {}, [], String(c))))))),
  ]);
  return html("div", { class: "table-scroll" }, [t]);
}

/** A design's form and degree, as the legend and the cards name it: "Bézier, degree 5". */
function formName(d) { return `${d.form === "bezier" ? "Bézier" : "B-spline"}, degree ${d.degree}`; }

function radiusText(r) { return r === "inf" ? "∞" : `${fmt(Math.abs(r), 2)} m`; }

/** The Transition tab: its form, charts and numbers, in the section #designer-view of index.html. */
export class DesignerView {
  constructor(section) {
    this.root = section;
    this.form = section.querySelector("#design-form");
    this.state = {
      spec: null,
      view: { comb: true, combScale: 0, compare: false, equal: false },
      result: null,  // the last valid answer of /api/design
      cases: null,  // /api/cases
      limits: null,  // /api/limits: the request limits and the form's defaults (speed, comfort limit, largest angle)
      frozen: null,  // the chart domain while a handle is dragged
    };
    this.request = latestOnly((spec) => this.compute(spec));
  }

  /** Build the Conditions, Form and Comfort fieldsets (fields.js) after the general error box. */
  buildForm() {
    const row = (text, f) => [labelled(text, f.el, "row"), f.error];
    const kase = field("case", { kind: "choice", options: CASES, id: "case" });
    const delta = field("delta", { id: "delta", attrs: { required: true } });
    const ends = html("div", { class: "ends" }, [["start", "Start (x = 0)"], ["end", "End (x = Δ)"]].map(([end, title]) => {
      const box = html("fieldset", { class: "end", "data-end": end }, [html("legend", {}, [], title)]);
      for (const [key, text, kind, placeholder] of END_FIELDS) {
        const f = field(`${end}.${key}`, { kind, placeholder, id: `${end}-${key}` });
        box.append(labelled(text, f.el), f.error);
      }
      const smooth = field(`${end}.smooth`, { kind: "checkbox", id: `${end}-smooth` });
      box.append(html("label", { class: "check" }, [smooth.el, " smooth curvature"]), smooth.error);
      return box;
    }));
    const conditions = html("fieldset", {}, [html("legend", {}, [], "Conditions"),
      ...row("Case", kase), html("p", { class: "case-note", id: "case-note" }), ...row("Δ (m)", delta), ends]);

    const formError = errorSlot("form", "form-error");  // the radios' one slot
    const radio = (value, text) => html("label", { class: "check" }, [html("input", {
      type: "radio", name: "form", value, "data-field": "form", "data-kind": "choice",
      "aria-describedby": formError.id,
    }), ` ${text}`]);
    const degree = field("degree", { kind: "whole", placeholder: "minimal", id: "degree" });
    const knots = field("interior_knots", { kind: "text", placeholder: "even, e.g. 0.3, 0.6", id: "interior-knots" });
    const shape = html("fieldset", {}, [html("legend", {}, [], "Form"),
      html("div", { class: "radios", role: "radiogroup", "aria-label": "Form" },
        [radio("bezier", "Bézier"), radio("bspline", "B-spline")]), formError,
      ...row("degree", degree), ...row("interior knots", knots)]);
    shape.querySelector('input[value="bezier"]').checked = true;

    const speed = field("speed_kmh", { id: "speed-kmh" });
    const limit = field("comfort_limit", { id: "comfort-limit" });
    const comfort = html("fieldset", {}, [html("legend", {}, [], "Comfort"),
      ...row("speed (km/h)", speed), ...row("limit on |z| (m/s³)", limit)]);
    this.root.querySelector("#design-error").after(conditions, shape, comfort);
  }

  // ------------------------------------------------------------ spec <-> form
  control(name) { return this.form.querySelector(`[data-field="${name}"]`); }

  /** The spec the form describes (what is sent to the API and kept in the URL). */
  readForm() {
    const spec = {};
    const kase = this.control("case").value;
    if (kase) spec.case = kase;
    spec.form = this.form.querySelector('input[name="form"]:checked').value;
    const put = (table, key, value) => { if (value !== undefined) table[key] = value; };
    put(spec, "delta", readField(this.control("delta")));
    put(spec, "degree", readField(this.control("degree")));
    put(spec, "interior_knots", readKnots(this.control("interior_knots")));
    for (const end of ["start", "end"]) {
      const table = {};
      for (const [key] of END_FIELDS) {
        const input = this.control(`${end}.${key}`);
        if (!input.disabled) put(table, key, readField(input));
      }
      const smooth = this.control(`${end}.smooth`);
      if (!smooth.disabled && smooth.checked) table.smooth = true;
      spec[end] = table;
    }
    put(spec, "speed_kmh", readField(this.control("speed_kmh")));
    put(spec, "comfort_limit", readField(this.control("comfort_limit")));
    if (this.state.spec && this.state.spec.place) spec.place = this.state.spec.place;  // kept from an opened file
    return spec;
  }

  /** Fill the form from a spec; the case decides which fields are fixed (disabled) and which are free. */
  writeForm(spec) {
    this.control("case").value = spec.case || "";
    for (const radio of this.form.querySelectorAll('input[name="form"]')) radio.checked = radio.value === (spec.form || "bezier");
    this.control("delta").value = fieldText(spec.delta);
    this.control("degree").value = fieldText(spec.degree);
    this.control("interior_knots").value = Array.isArray(spec.interior_knots) ? spec.interior_knots.join(", ")
      : fieldText(spec.interior_knots);
    const defaults = this.state.limits.defaults;  // the server's: the values a spec without them gets
    const kmh = spec.speed_kmh !== undefined ? spec.speed_kmh
      : (spec.speed !== undefined ? spec.speed * KMH_PER_MS : defaults.speed_kmh);
    this.control("speed_kmh").value = fieldText(typeof kmh === "number" ? Number(kmh.toPrecision(12)) : kmh);
    this.control("comfort_limit").value = fieldText(spec.comfort_limit !== undefined ? spec.comfort_limit
      : defaults.comfort_limit);
    const imposes = spec.case && this.state.cases && this.state.cases[spec.case] ? this.state.cases[spec.case].imposes : null;
    for (const end of ["start", "end"]) {
      const table = spec[end] || {};
      const fixed = imposes ? imposes[end] : null;
      for (const [name] of END_FIELDS) {
        const input = this.control(`${end}.${name}`);
        let value = table[name];
        if (name === "radius" && value === undefined && table.curvature !== undefined) {
          value = table.curvature === 0 ? "inf" : 1 / table.curvature;
        }
        if (fixed && name in fixed && fixed[name] !== null) {
          input.value = fieldText(fixed[name]);
          input.disabled = true;
          input.title = `fixed by case ${spec.case}`;
        } else if (fixed && !(name in fixed)) {
          input.value = "";
          input.disabled = true;
          input.title = `free in case ${spec.case}`;
        } else {
          input.value = fieldText(value);
          input.disabled = false;
          input.title = "";
        }
      }
      const smooth = this.control(`${end}.smooth`);
      if (fixed) {
        smooth.checked = fixed.smooth === true;
        smooth.disabled = true;
      } else {
        smooth.checked = table.smooth === true || table.curvature_rate === 0;
        smooth.disabled = false;
      }
    }
    const note = this.root.querySelector("#case-note");
    note.textContent = spec.case && this.state.cases && this.state.cases[spec.case] ? this.state.cases[spec.case].title : "";
  }

  /** The form as the custom case: the case's fixed values become ordinary conditions. */
  toCustom() {
    const spec = this.readForm();
    const kase = spec.case;
    if (!kase || !this.state.cases[kase]) return spec;
    const fixed = this.state.cases[kase].imposes;
    for (const end of ["start", "end"]) {
      for (const [name, value] of Object.entries(fixed[end])) {
        if (value === null) continue;
        spec[end][name] = value;
      }
    }
    delete spec.case;
    return spec;
  }

  toCustomFrom(spec) {
    // The case select was set to "custom": keep the current curve, with the case's fixed values spelled out.
    const previous = spec && spec.case;
    this.control("case").value = previous || "";
    const custom = this.toCustom();
    this.control("case").value = "";
    return custom;
  }

  // ------------------------------------------------------------------ errors
  /** Show an API error next to its field (or above the form) and grey the last valid figure. */
  showError(error) {
    this.errors.show(error);
    for (const el of [this.curveChart.el, this.zChart.el]) el.classList.add("stale");
  }

  // ------------------------------------------------------------------ update
  /** Design the spec and draw it; or show why not (at most one request in flight: latestOnly). */
  async compute(spec) {
    try {
      const result = await api("/api/design", { spec, samples: 300, compare: this.state.view.compare });
      this.state.result = result;
      this.errors.clear();
      for (const el of [this.curveChart.el, this.zChart.el]) el.classList.remove("stale");
      this.draw();
      this.numbers();
      this.root.dataset.revision = String(Number(this.root.dataset.revision || 0) + 1);  // test interface (main.js)
    } catch (error) {
      if (!(error instanceof ApiError)) throw error;
      this.showError(error);
      this.root.dataset.errors = String(Number(this.root.dataset.errors || 0) + 1);  // test interface (main.js)
    }
  }

  changed() {
    this.state.spec = this.readForm();
    setHashValue("design", { spec: this.state.spec, view: this.state.view });
    this.request(this.state.spec);
  }

  // ------------------------------------------------------------------ charts
  combScale(design) {
    // Default: the longest tooth is a fifth of the curve's height or Δ/8, whichever is larger; the slider
    // multiplies it by 10^value.
    const k = design.samples.curvature.reduce((m, v) => Math.max(m, Math.abs(v)), 0);
    if (k === 0) return 0;
    const [y0, y1] = extent(design.samples.y, 0);
    const base = Math.max((y1 - y0) / 4, design.delta / 16) / k;
    return base * Math.pow(10, this.state.view.combScale);
  }

  domainFor(designs) {
    const xs = [], ys = [];
    for (const d of designs) {
      for (const [x, y] of d.control_points) { xs.push(x); ys.push(y); }
      ys.push(...d.samples.y);
      if (this.state.view.comb) {
        const s = this.combScale(designs[0]);
        d.samples.comb.forEach(([u, v], i) => { xs.push(d.samples.x[i] + s * u); ys.push(d.samples.y[i] + s * v); });
      }
    }
    const delta = designs[0].delta;
    xs.push(-0.1 * delta, 1.1 * delta);
    const [x0, x1] = extent(xs, 0.02);
    const [y0, y1] = extent(ys, 0.12);
    return [x0, x1, y0, y1];
  }

  /** Charts as wide in their viewBox as on the screen, so that their text keeps its CSS size. */
  sizeCharts() {
    const width = Math.max(360, Math.round(this.curveChart.el.getBoundingClientRect().width || 960));
    this.curveChart.resize(width, Math.round(Math.min(460, Math.max(300, 0.44 * width))));
    this.zChart.resize(width, Math.round(Math.min(260, Math.max(190, 0.24 * width))));
  }

  draw() {
    this.sizeCharts();
    const designs = this.state.result.designs;
    const main = designs[0];
    const [x0, x1, y0, y1] = this.state.frozen || this.domainFor(designs);
    this.curveChart.setDomain(x0, x1, y0, y1, this.state.view.equal && !this.state.frozen);
    this.curveChart.reset({ xlabel: "x (m)", ylabel: "y (m)" });
    if (this.state.frozen) this.state.frozen = this.curveChart.domain;

    const scale = this.combScale(main);
    designs.forEach((d, n) => {
      const other = n > 0 ? " other" : "";
      const g = svg("g", { class: `design${other}`, "data-form": d.form, "data-degree": d.degree }, this.curveChart.plot);
      if (this.state.view.comb && n === 0 && scale > 0) {
        const comb = svg("g", { class: "comb" }, g);
        const tips = d.samples.x.map((x, i) => [x + scale * d.samples.comb[i][0], d.samples.y[i] + scale * d.samples.comb[i][1]]);
        tips.forEach(([u, v], i) => {
          if (i % 2) return;
          this.curveChart.line([[d.samples.x[i], d.samples.y[i]], [u, v]], { class: "comb-tooth" }, comb);
        });
        this.curveChart.line(tips, { class: "comb-envelope" }, comb);
      }
      this.curveChart.line(d.control_points, { class: `polygon${other}` }, g);
      this.curveChart.line(d.samples.x.map((x, i) => [x, d.samples.y[i]]), { class: `curve${other}`, "data-form": d.form }, g);
    });

    // Knots of a B-spline on the curve, control points with labels, the I and E marks.
    designs.forEach((d, n) => {
      const other = n > 0 ? " other" : "";
      const layer = svg("g", { class: `points${other}`, "data-form": d.form }, this.curveChart.overlay);
      for (const x of d.breakpoints.slice(1, -1)) {
        const i = d.samples.x.findIndex((u) => u >= x);
        this.curveChart.dot(x, d.samples.y[Math.max(0, i)], 3, { class: "knot-mark" }, `knot at x = ${fmt(x)} m`, layer);
      }
      d.control_points.forEach(([x, y], k) => {
        const title = `${d.form === "bezier" ? "Bézier" : "B-spline"} P${k}\nx = ${fmt(x)} m\ny = ${fmt(y)} m`;
        this.curveChart.dot(x, y, n === 0 ? 4.5 : 3.5, {
          class: `control-point${other}`, "data-index": k, "data-x": x, "data-y": y, "data-form": d.form, tabindex: n === 0 ? 0 : null,
        }, title, layer);
        if (n === 0) this.curveChart.label(x, y, `P${k}`, { dx: 6, dy: -8, cls: "label small" }, layer);
      });
    });
    const marks = svg("g", { class: "marks" }, this.curveChart.overlay);
    for (const p of main.marks.inflections) {
      this.curveChart.dot(p.x, p.y, 5.5, { class: "mark-i", "data-x": p.x }, `inflection I\nx = ${fmt(p.x)} m`, marks);
      this.curveChart.label(p.x, p.y, "I", { dx: 8, dy: 14, cls: "label" }, marks);
    }
    for (const p of main.marks.curvature_extrema) {
      const r = p.radius === "inf" ? "∞" : `${fmt(Math.abs(p.radius), 1)} m`;
      this.curveChart.dot(p.x, p.y, 5.5, { class: "mark-e", "data-x": p.x }, `curvature ${p.kind} E\nx = ${fmt(p.x)} m\n|R| = ${r}`, marks);
      this.curveChart.label(p.x, p.y, "E", { dx: 8, dy: 14, cls: "label" }, marks);
    }
    this.drawHandles(main);
    this.legend([
      ["curve", formName(main)],
      ...(designs[1] ? [["curve other", formName(designs[1])]] : []),
      ["polygon", "control polygon"],
      ...(this.state.view.comb ? [["comb-envelope", "curvature comb"]] : []),
    ]);
    this.scaleNote();
    this.describeCurve(main, designs[1]);
    this.drawZ(designs);
  }

  /** The curve chart's text alternative (charts.js): the drawn samples of y and κ, and the points it marks. */
  describeCurve(d, other) {
    const s = d.samples;
    const count = (n, one, many) => `${n} ${n === 1 ? one : many}`;
    const m = d.marks;
    this.curveChart.describe({
      summary: `y and the curvature κ (the comb) at the ${s.x.length} points drawn of the curve (${formName(d)}), its `
        + `${count(d.control_points.length, "control point", "control points")}, `
        + `${count(m.inflections.length, "inflection", "inflections")} and `
        + `${count(m.curvature_extrema.length, "curvature extremum", "curvature extrema")}`
        + (other ? ` (the other form overlaid, ${formName(other)}, is in the numbers below)` : ""),
      columns: ["x (m)", "y (m)", "κ (1/m)"],
      rows: s.x.map((x, i) => [x, s.y[i], s.curvature[i]]),
      marks: {
        columns: ["point", "x (m)", "y (m)", "radius (m)"],
        rows: [
          ...d.control_points.map(([x, y], k) => [`control point P${k}`, x, y, null]),
          ...d.breakpoints.slice(1, -1).map((x) => ["knot", x, null, null]),
          ...m.inflections.map((p) => ["inflection I", p.x, p.y, null]),
          ...m.curvature_extrema.map((p) => [`curvature ${p.kind} E`, p.x, p.y, p.radius]),
        ],
      },
    });
  }

  /** The legend, in a row above the figure: it never hides the curve's ends or the handles. */
  legend(rows) {
    drawLegend(this.root.querySelector("#curve-legend"), rows);
  }

  /**
   * Say on the figure how much y is stretched against x: the ratio of the axes' scales (px per m in y over px
   * per m in x), 1 with "equal scale".
   */
  scaleNote() {
    const [x0, x1, y0, y1] = this.curveChart.domain, i = this.curveChart.inner;
    const factor = ((i.y1 - i.y0) / (y1 - y0)) / ((i.x1 - i.x0) / (x1 - x0));
    const note = this.root.querySelector("#curve-scale-note");
    const even = Math.abs(factor - 1) < 5e-4;
    note.textContent = even ? "y × 1 (true to scale)"
      : `y × ${fmtSig(factor, 3)} (${factor > 1 ? "exaggerated" : "compressed"})`;
    note.classList.toggle("distorted", !even);
    note.title = even ? "one metre is as long in y as in x"
      : `one metre in y is drawn ${fmtSig(factor, 3)} times as long as one metre in x`;
  }

  drawZ(designs) {
    const main = designs[0];
    const limit = main.comfort_limit;
    const zs = designs.flatMap((d) => d.samples.z);
    const peak = Math.max(limit, ...zs.map(Math.abs)) * 1.15;
    this.zChart.setDomain(this.curveChart.domain[0], this.curveChart.domain[1], -peak, peak);
    this.zChart.reset({ xlabel: "x (m)", ylabel: "z (m/s³)" });
    svg("rect", { x: this.zChart.inner.x0, width: this.zChart.inner.x1 - this.zChart.inner.x0, y: this.zChart.y(peak), height: this.zChart.y(limit) - this.zChart.y(peak), class: "limit-band" }, this.zChart.plot);
    svg("rect", { x: this.zChart.inner.x0, width: this.zChart.inner.x1 - this.zChart.inner.x0, y: this.zChart.y(-limit), height: this.zChart.y(-peak) - this.zChart.y(-limit), class: "limit-band" }, this.zChart.plot);
    this.zChart.hline(limit, { class: "limit-line" });
    this.zChart.hline(-limit, { class: "limit-line" });
    this.zChart.label(this.curveChart.domain[0], limit, `comfort limit ±${fmtSig(limit)} m/s³`, { dx: 6, dy: -5, cls: "label small" });
    for (const p of main.marks.inflections) {
      this.zChart.vline(p.x, { class: "mark-line i" });
      this.zChart.label(p.x, peak, "I", { dx: 4, dy: 14, cls: "label small" });
    }
    for (const p of main.marks.curvature_extrema) {
      this.zChart.vline(p.x, { class: "mark-line e" });
      this.zChart.label(p.x, peak, "E", { dx: 4, dy: 14, cls: "label small" });
    }
    designs.forEach((d, n) => {
      this.zChart.line(d.samples.x.map((x, i) => [x, d.samples.z[i]]), { class: `z-line${n ? " other" : ""}`, "data-form": d.form });
    });
    const m = main.marks.max_abs_z;
    this.zChart.dot(m.x, m.z, 5, { class: "mark-z", "data-x": m.x, "data-z": m.z }, `max |z| = ${fmt(Math.abs(m.z))} m/s³\nat x = ${fmt(m.x)} m, station ${fmt(m.station)} m`);
    const nearRight = this.zChart.x(m.x) > this.zChart.inner.x1 - 120;  // keep the label inside the plot
    this.zChart.label(m.x, m.z, `max |z| ${fmt(Math.abs(m.z))}`, {
      dx: nearRight ? -8 : 8, dy: m.z >= 0 ? -8 : 16, anchor: nearRight ? "end" : "start", cls: "label small",
    });
    this.zChart.describe({
      summary: `z at the ${main.samples.x.length} points drawn of the curve (${formName(main)}) at ${fmt(main.speed_kmh, 1)} `
        + `km/h; max |z| = ${fmt(Math.abs(m.z))} m/s³ at x = ${fmt(m.x)} m, against the comfort limit `
        + `±${fmtSig(limit)} m/s³`,
      columns: ["x (m)", "z (m/s³)"],
      rows: main.samples.x.map((x, i) => [x, main.samples.z[i]]),
      marks: {
        columns: ["point", "x (m)", "z (m/s³)"],
        rows: [
          ["max |z|", m.x, m.z], ["comfort limit", null, limit], ["comfort limit", null, -limit],
          ...main.marks.inflections.map((p) => ["inflection I", p.x, null]),
          ...main.marks.curvature_extrema.map((p) => [`curvature ${p.kind} E`, p.x, null]),
        ],
      },
    });
  }

  // ----------------------------------------------------------------- handles
  screenDirection(angle) {
    // The tangent at `angle` (degrees, in data units) as a unit vector in pixels.
    const [x0, x1, y0, y1] = this.curveChart.domain, i = this.curveChart.inner;
    const sx = (i.x1 - i.x0) / (x1 - x0), sy = (i.y1 - i.y0) / (y1 - y0);
    const a = angle * Math.PI / 180;
    const dx = sx * Math.cos(a), dy = -sy * Math.sin(a);
    const n = Math.hypot(dx, dy);
    return [dx / n, dy / n];
  }

  drawHandles(design) {
    const limit = this.state.limits.defaults.max_angle_deg;  // degrees: the server's, inside |angle| < 90
    const layer = svg("g", { class: "handles" }, this.curveChart.overlay);
    for (const [index, end] of ["start", "end"].entries()) {
      const input = this.control(`${end}.angle`);
      if (input.disabled) continue;
      const e = design.ends[index];
      const [ux, uy] = this.screenDirection(e.angle);
      const sign = index === 0 ? -1 : 1;  // the start handle points back along the tangent, the end one ahead
      const px = this.curveChart.x(e.x), py = this.curveChart.y(e.y);
      const hx = px + sign * HANDLE_ARM * ux, hy = py + sign * HANDLE_ARM * uy;
      svg("line", { x1: px, y1: py, x2: hx, y2: hy, class: "handle-arm" }, layer);
      const handle = svg("circle", {
        cx: hx, cy: hy, r: 8, class: "handle", tabindex: 0, role: "slider", id: `${end}-angle-handle`,
        "aria-label": `${end} tangent angle, degrees`, "aria-valuemin": -limit, "aria-valuemax": limit,
        "aria-valuenow": e.angle.toFixed(4), "aria-valuetext": `${fmt(e.angle, 2)} degrees`, "data-end": end,
      }, layer);
      svg("title", {}, handle, `${end} tangent angle ${fmt(e.angle, 4)}° — drag, or use the arrow keys`);
      this.dragHandle(handle, (p) => {
        const dx = (p[0] - e.x) * sign, dy = (p[1] - e.y) * sign;
        if (dx <= 0) return null;
        const angle = Math.max(-limit, Math.min(limit, Math.atan2(dy, dx) * 180 / Math.PI));
        input.value = String(Number(angle.toFixed(4)));
        return true;
      });
      this.keyHandle(handle, input, 0.1, 1, -limit, limit);
    }
    const deltaInput = this.control("delta");
    const e = design.ends[1];
    const side = 14;
    const handle = svg("rect", {
      x: this.curveChart.x(e.x) - side / 2, y: this.curveChart.y(e.y) - side / 2, width: side, height: side, class: "handle",
      tabindex: 0, role: "slider", id: "delta-handle", "aria-label": "delta, m", "aria-valuenow": e.x, "aria-valuemin": 0,
      "aria-valuemax": this.maxDelta(), "aria-valuetext": `Δ = ${fmt(e.x)} m`,
    }, layer);
    svg("title", {}, handle, `Δ = ${fmt(e.x)} m — drag sideways, or use the arrow keys`);
    this.dragHandle(handle, (p) => {
      const min = 1e-3 * Math.max(1, design.delta);
      deltaInput.value = String(Number(Math.max(min, p[0]).toPrecision(7)));
      return true;
    });
    this.keyHandle(handle, deltaInput, 1, 10, 1e-3, this.maxDelta());
  }

  /** The largest Δ (m) the server takes: its limit on any length (/api/limits). */
  maxDelta() { return this.state.limits.max_magnitude; }

  dragHandle(el, move) {
    // The figure is redrawn while the handle moves (the handle with it), so the drag follows the
    // pointer on the window, not on the handle element.
    el.addEventListener("pointerdown", (event) => {
      event.preventDefault();
      el.classList.add("dragging");
      this.state.frozen = this.curveChart.domain.slice();
      const onMove = (ev) => { if (move(this.curveChart.invert(ev))) this.changed(); };
      const onUp = (ev) => {
        window.removeEventListener("pointermove", onMove);
        window.removeEventListener("pointerup", onUp);
        window.removeEventListener("pointercancel", onUp);
        if (ev.type === "pointerup") move(this.curveChart.invert(ev));
        this.state.frozen = null;
        this.changed();
      };
      window.addEventListener("pointermove", onMove);
      window.addEventListener("pointerup", onUp);
      window.addEventListener("pointercancel", onUp);
    });
  }

  keyHandle(el, input, step, bigStep, low, high) {
    el.addEventListener("keydown", (event) => {
      const dir = { ArrowUp: 1, ArrowRight: 1, ArrowDown: -1, ArrowLeft: -1 }[event.key];
      if (!dir) return;
      event.preventDefault();
      const typed = parseNumber(input.value);
      const value = typeof typed === "number" ? typed : 0;
      input.value = String(Number(Math.max(low, Math.min(high, value + dir * (event.shiftKey ? bigStep : step))).toFixed(6)));
      this.changed();
      requestAnimationFrame(() => { const again = document.getElementById(el.id); if (again) again.focus(); });
    });
  }

  numbers() {
    const box = this.root.querySelector("#numbers");
    box.replaceChildren();
    for (const d of this.state.result.designs) {
      const name = formName(d);
      const z = d.max_abs_z;
      const verdict = html("span", { class: d.exceeds_comfort_limit ? "fail" : "pass", id: d === this.state.result.designs[0] ? "design-verdict" : null },
        [], d.exceeds_comfort_limit ? `FAIL: exceeds ${fmtSig(d.comfort_limit)} m/s³` : `PASS: within ${fmtSig(d.comfort_limit)} m/s³`);
      const rows = [
        ["Δ", `${fmt(d.delta)} m`],
        ["length", `${fmt(d.length)} m`],
        ["min |R|", `${radiusText(d.min_abs_radius.radius)} at x = ${fmt(d.min_abs_radius.x)} m`],
        ["max |z|", `${fmt(Math.abs(z.z))} m/s³ at x = ${fmt(z.x)} m`],
        ["comfort", verdict],
        ["speed", `${fmt(d.speed_kmh, 1)} km/h (${fmt(d.speed, 3)} m/s)`],
        ["inflections", d.inflections.length ? d.inflections.map((x) => `x = ${fmt(x)} m`).join(", ") : "none"],
        ["curvature extrema", d.curvature_extrema.length ? d.curvature_extrema.map((e) => `${e.kind} |R| = ${radiusText(e.radius)} at x = ${fmt(e.x)} m`).join("; ") : "none"],
      ];
      const kv = html("table", { class: "kv" }, [html("tbody", {}, rows.map(([k, v]) => html("tr", {}, [html("td", {}, [], k), v instanceof Node ? html("td", {}, [v]) : html("td", {}, [], v)])))]);
      box.appendChild(card(`Summary — ${name}`, kv));

      const points = d.control_points.map(([x, y], k) => [`P${k}`, fmt(x, 4), fmt(y, 4), fmt(y / d.delta, 5)]);
      const pointsTable = table(["", "x (m)", "y (m)", "y / Δ"], points, { class: "control-points", "data-form": d.form });
      const knots = html("p", { class: "mono" }, [], d.form === "bspline" ? `knots (paper notation, × Δ): ${d.paper_knots.map((t) => fmtSig(t, 6)).join(", ")}` : "Bézier: no interior knots");
      box.appendChild(card(`Control points — ${name}`, html("div", {}, [pointsTable, knots]), () =>
        ["k\tx_m\ty_m", ...d.control_points.map(([x, y], k) => `${k}\t${x}\t${y}`),
          ...(d.form === "bspline" ? ["", `knots\t${d.knots.join("\t")}`] : [])].join("\n")));

      const coeffRows = d.power_coefficients.map((p) => [`${fmt(p.x_start, 2)}–${fmt(p.x_end, 2)}`, ...p.coefficients.map((c) => fmtSig(c, 6))]);
      const head = ["span x (m)", ...d.power_coefficients[0].coefficients.map((_, j) => `c${j}`)];
      box.appendChild(card(`Power basis (Kobryń): y = Σ cⱼ xʲ — ${name}`, table(head, coeffRows, { class: "power" }), () =>
        ["x_start_m\tx_end_m\t" + head.slice(1).join("\t"), ...d.power_coefficients.map((p) => [p.x_start, p.x_end, ...p.coefficients].join("\t"))].join("\n"), true));
    }
    if (this.state.result.compare_error) {
      box.appendChild(card("Other form", html("p", { class: "fail" }, [], this.state.result.compare_error)));
    }
  }

  // ------------------------------------------------------------------ files
  async open() {
    try {
      const file = await openSpec("design");
      if (!file) return;
      this.state.spec = file.spec;
      this.writeForm(this.state.spec);
      this.changed();
    } catch (error) {
      if (!(error instanceof ApiError)) throw error;
      this.showError(new ApiError(error.status, error.message, null));  // about the file: above the form
    }
  }

  async save(syntax) {
    const status = this.root.querySelector("#export-status");
    try {
      say(status, `Saved ${await saveSpec(this.readForm(), syntax, "transition")}.`);
    } catch (error) {
      if (!(error instanceof ApiError)) throw error;
      say(status, error.message, true);
    }
  }

  // ------------------------------------------------------------------- init
  async start() {
    this.buildForm();
    this.errors = new ErrorBinder(this.form, this.root.querySelector("#design-error"), ALIASES);
    this.curveChart = new Chart(this.root.querySelector("#curve-chart"), { width: 960, height: 420 });
    this.zChart = new Chart(this.root.querySelector("#z-chart"), { width: 960, height: 230 });
    new Tooltip().titles(this.curveChart.el, this.zChart.el);
    new ExportButtons(this.root.querySelector("#design-exports"), this.root.querySelector("#export-status"), "curve",
      (format) => ({ spec: this.readForm(), format, name: "transition" }));
    // Redrawn when the figure's width changes (observed on the figure: on a narrow screen .content has no box).
    let width = 0;
    const figure = this.root.querySelector("#curve-figure");
    new ResizeObserver(() => {
      const w = figure.clientWidth;
      if (w && Math.abs(w - width) > 1) { width = w; if (this.state.result && !this.state.frozen) requestAnimationFrame(() => this.draw()); }
    }).observe(figure);
    [this.state.cases, this.state.limits] = await Promise.all([api("/api/cases"), serverLimits()]);
    const saved = hashValue("design");
    if (saved && saved.spec) {
      this.state.spec = saved.spec;
      Object.assign(this.state.view, saved.view || {});
    } else {
      this.state.spec = this.state.cases[DEFAULT_CASE].spec;
    }
    const combScaleInput = this.root.querySelector("#comb-scale");
    const combText = () => combScaleInput.setAttribute("aria-valuetext",
      `${fmtSig(Math.pow(10, this.state.view.combScale), 3)} times the default`);
    this.root.querySelector("#show-comb").checked = this.state.view.comb;
    combScaleInput.value = this.state.view.combScale;
    combText();
    this.root.querySelector("#compare").checked = this.state.view.compare;
    this.root.querySelector("#equal-scale").checked = this.state.view.equal;
    this.writeForm(this.state.spec);

    this.form.addEventListener("submit", (event) => event.preventDefault());
    this.form.addEventListener("input", (event) => {
      const t = event.target;
      if (t.dataset.field && t.id !== "case" && t.name !== "form") this.changed();
    });
    this.control("case").addEventListener("change", () => {
      const kase = this.control("case").value;
      this.state.spec = kase ? this.state.cases[kase].spec : this.toCustomFrom(this.state.spec);
      this.writeForm(this.state.spec);
      this.changed();
    });
    for (const radio of this.form.querySelectorAll('input[name="form"]')) radio.addEventListener("change", () => this.changed());
    this.root.querySelector("#show-comb").addEventListener("change", (e) => { this.state.view.comb = e.target.checked; this.changed(); });
    combScaleInput.addEventListener("input", (e) => { this.state.view.combScale = Number(e.target.value); combText(); this.changed(); });
    this.root.querySelector("#compare").addEventListener("change", (e) => { this.state.view.compare = e.target.checked; this.changed(); });
    this.root.querySelector("#equal-scale").addEventListener("change", (e) => { this.state.view.equal = e.target.checked; this.changed(); });
    this.root.querySelector("#open-spec").addEventListener("click", () => this.open());
    this.root.querySelector("#save-toml").addEventListener("click", () => this.save("toml"));
    this.root.querySelector("#save-json").addEventListener("click", () => this.save("json"));
    this.root.querySelector("#copy-link").addEventListener("click", async () => {
      await copyText(location.href);
      say(this.root.querySelector("#export-status"), "A link to this design is on the clipboard.");
    });
    this.changed();
  }
}

/** Build the Transition tab in its section and open the design of the URL hash (or the paper's case c). */
export function initDesigner(section) {
  const view = new DesignerView(section);
  view.start();
  initDesignerTwin(section.querySelector(".content"));  // another family beside its twin (designer-twin.js)
  return view;
}
