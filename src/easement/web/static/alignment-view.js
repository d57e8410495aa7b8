// easement web page: the Alignment view — a whole route from its PIs and its vertical profile.
//
// The form edits an alignment spec (the keys of an `easement alignment` spec file, see
// easement.alignment.spec) held as a plain object; every edit writes it to the URL hash (key "alignment")
// and asks POST /api/alignment to lay the route out, check it and sample it.  The answer is drawn as the
// plan (true to scale), the curvature diagram, z = v³ dκ/dl, the vertical profile and the design-check
// report.  A spec the server refuses keeps the last valid drawing (greyed) and shows the message next to
// the input its field names (fields.js; data-field = the spec path, e.g. "pi[1].radius").
//
// AlignmentView is one object, its methods in one module per concern: this one (building the view, loading,
// computing, errors), alignment-form.js (the form and its edits), alignment-plan.js (the plan, zoom and pan),
// alignment-stations.js (the charts over the stations and the cursor), alignment-report.js (checks, violations
// and tables), alignment-twins.js (each family transition beside its polynomial twin); alignment-route.js and
// alignment-labels.js hold what they share; alignment-crossfall.js the cant or superelevation card and fields.  Its test interface (data attributes) is listed in main.js.
//
// The plan zooms (wheel or pinch about the pointer, the +/− buttons, "+"/"-" keys about the centre) and pans
// (drag, arrow keys); its view survives edits until "fit" (or 0, Home) or a new spec; choosing a violation
// zooms to it.

import { ApiError, api, serverLimits } from "./api.js";
import { Chart, Tooltip, chartData } from "./charts.js";
import { copyText, hashValue, html, latestOnly, setHashValue, svg } from "./common.js";
import { ErrorBinder, parseNumber, readField } from "./fields.js";
import {
  ALIGNMENT_ACCEPT, ExportButtons, base64Bytes, chooseFile, isAlignmentFile, parseSpecFile, readAlignmentFile, saveSpec,
  say,
} from "./files.js";
import { FormPart, byElements } from "./alignment-form.js";
import { PlanPart } from "./alignment-plan.js";
import { ReportPart } from "./alignment-report.js";
import { clone, isTable, routeSeries, setPath, violationKey } from "./alignment-route.js";
import { StationPart } from "./alignment-stations.js";
import { TwinPart } from "./alignment-twins.js";
import { CrossfallPart } from "./alignment-crossfall.js";

const MARGIN = { top: 26, right: 18, bottom: 38, left: 78 };  // px round a station chart
/** The design keys a route keeps when another tool's file (which has none) is opened in its place. */
const DESIGN_KEYS = ["speed_kmh", "speed", "e_max", "f_max", "comfort_limit", "g"];
/** The request fields of POST /api/alignment/file → the file box's controls that show their errors. */
const FILE_FIELDS = { data: "file.data", file_name: "file.data", name: "file.name" };
/** Formats of other tools' files, for a person. */
const FILE_FORMATS = { ifc: "IFC 4.3", landxml: "LandXML 1.2" };

/**
 * Build the Alignment view in its <section> and open the spec of the URL hash (or the example road).
 *
 * @param {HTMLElement} section - the empty #alignment-view section (a 2-column grid).
 */
export function initAlignment(section) {
  const view = new AlignmentView(section);
  view.start();
  return view;
}

export class AlignmentView {
  constructor(section) {
    this.section = section;
    this.spec = null;        // the spec being edited
    this.result = null;      // the last valid answer of /api/alignment
    this.series = null;      // routeSeries(this.result)
    this.error = null;       // the ApiError of the current spec, or null
    this.selected = null;    // key of the highlighted violation
    this.planView = null;    // the user's plan view {cx, cy, scale} (m, m, m per px), or null: the whole route
    this.planFit = null;     // the fitted view of the last drawn plan, {cx, cy, scale}
    this.drag = null;        // a pan in progress: {id, x, y (client px), view, moved}
    this.planFrame = 0;      // a pending requestAnimationFrame of the plan, or 0
    this.requested = 0;      // edits asked for, to know when the last answer is in
    this.stashes = new WeakMap();  // per PI table: keys put aside when its type changed
    this.profileStash = null;
    this.uid = 0;            // ids of the form's controls that are no spec field
    this.svgCharts = new Map();  // svg → its Chart (resized for each drawing)
    this.families = null;    // GET /api/families: [{name, formula, ifc, kind}], once it is in
    this.sourceFile = null;  // another tool's file opened: {name, data (base64), names, format}, or null
    this.build();
    this.request = latestOnly(() => this.compute());
  }

  build() {
    const s = this.section;
    s.classList.add("alignment");
    s.dataset.state = "loading";
    const button = (text, attrs = {}) => html("button", { type: "button", ...attrs }, [], text);

    this.openButton = button("Open…", {
      title: "Open an alignment spec file (.toml or .json), or another tool's alignment file (.ifc, .xml)",
    });
    this.saveToml = button("Save TOML", { title: "Save the spec as a TOML file" });
    this.saveJson = button("Save JSON", { title: "Save the spec as a JSON file" });
    this.exampleButton = button("Load example", { title: "Open the example road at 100 km/h" });
    this.linkButton = button("Copy link", { title: "Copy a link that reopens this alignment" });
    this.fileStatus = html("p", { class: "status", role: "status", id: "alignment-file-status" });
    this.general = html("p", { class: "error general", role: "alert", id: "alignment-error", hidden: true });

    this.buildFileFields();
    this.buildElementFields();
    this.routeFields = html("fieldset", {}, [html("legend", {}, [], "Route and design criteria")]);
    this.minRadiusNote = html("p", { class: "case-note", id: "alignment-rmin-note" });
    this.pointFields = html("fieldset", {}, [html("legend", {}, [], "Start and end points (m)")]);
    this.piTable = html("table", { class: "al-table pi-table", "aria-label": "PIs" });
    this.addPiButton = button("Add PI", { title: "Add a PI before the end point", "data-action": "add-pi" });
    this.piFields = html("fieldset", {}, [
      html("legend", {}, [], "PIs (points of intersection)"),
      html("div", { class: "table-scroll" }, [this.piTable]),
      html("div", { class: "row-buttons" }, [this.addPiButton]),
    ]);
    this.profileToggle = html("input", { type: "checkbox", id: "alignment-profile-on", "data-structural": "profile" });
    this.vpiTable = html("table", { class: "al-table vpi-table", "aria-label": "VPIs" });
    this.addVpiButton = button("Add VPI", { title: "Add a VPI after the last one", "data-action": "add-vpi" });
    this.profileBody = html("div", {}, [
      html("div", { class: "table-scroll" }, [this.vpiTable]),
      html("div", { class: "row-buttons" }, [this.addVpiButton]),
    ]);
    this.profileFields = html("fieldset", {}, [
      html("legend", {}, [], "Vertical profile"),
      html("label", { class: "check" }, [this.profileToggle, " the route has a vertical profile"]),
      this.profileBody,
    ]);

    this.exportButtons = html("div", { class: "exports", id: "alignment-exports" });  // from /api/formats
    this.intervalInput = html("input", { id: "alignment-csv-interval", inputmode: "decimal", value: "20" });
    this.exportStatus = html("p", { class: "status", role: "status", id: "alignment-export-status" });
    const exportFields = html("fieldset", {}, [
      html("legend", {}, [], "Export"),
      this.exportButtons,
      this.exportStatus,  // right below the buttons, so that what became of a press is seen beside it
      html("label", { class: "row" }, ["CSV setting-out interval (m)", this.intervalInput]),
    ]);

    this.form = html("form", { class: "sidebar", id: "alignment-form", autocomplete: "off", novalidate: true }, [
      html("div", { class: "toolbar" },
        [this.openButton, this.saveToml, this.saveJson, this.exampleButton, this.linkButton]),
      this.fileStatus, this.general, this.fileFields, this.routeFields, this.pointFields, this.piFields,
      this.elementFields, this.profileFields, this.buildCrossfallFields(),
      exportFields,
    ]);
    this.buildRouteFields();

    // Content: the check report, then the charts, then the tables.
    this.status = html("span", { id: "alignment-status", class: "badge" }, [], "…");
    this.statusNote = html("span", { class: "status-note" });
    this.staleNote = html("p", { class: "stale-note", hidden: true }, [],
      "The spec has an error (see the form): this is the last valid layout.");
    this.checkNumbers = html("div", { class: "check-numbers" });
    this.violations = html("div", { class: "violations", id: "alignment-violations" });
    this.report = html("section", { class: "card checks-card", "aria-labelledby": "alignment-checks-title" }, [
      html("h2", { id: "alignment-checks-title" }, [
        html("span", {}, [html("span", { class: "route-name" }), " — design checks"]),
        html("span", { class: "status-line" }, [this.status, this.statusNote]),
      ]),
      this.staleNote, this.checkNumbers, this.violations,
    ]);

    const figure = (id, caption) => {
      const el = svg("svg", { id, role: "img", "aria-labelledby": `${id}-caption` });
      const box = html("figure", { class: "chart-box" }, [el, html("figcaption", { id: `${id}-caption` }, [], caption)]);
      return [box, el];
    };
    [this.planBox, this.planSvg] = figure("alignment-plan",
      "Plan, true to scale (map coordinates): the elements coloured by type, the tangent polygon through the PIs " +
      "and the key points with their stations. Wheel or +/− zooms, dragging or the arrow keys pan, 0 or Home " +
      "shows the whole route.");
    this.planSvg.setAttribute("tabindex", "0");
    this.planSvg.setAttribute("aria-keyshortcuts", "+ - ArrowLeft ArrowRight ArrowUp ArrowDown 0 Home");
    const zoomButton = (text, action, label) => html("button", {
      type: "button", class: "icon", "data-zoom": action, "aria-label": label, title: label,
    }, [], text);
    this.zoomControls = html("div", { class: "plan-zoom", role: "group", "aria-label": "Plan zoom", hidden: true }, [
      zoomButton("+", "in", "Zoom in on the plan"), zoomButton("−", "out", "Zoom out of the plan"),
      zoomButton("fit", "fit", "Show the whole route"),
    ]);
    this.planBox.classList.add("plan-box");
    this.planSvg.after(this.zoomControls);
    this.planLegend = html("div", { class: "plan-legend", id: "alignment-plan-legend" });
    this.planSvg.after(this.planLegend);
    [this.kappaBox, this.kappaSvg] = figure("alignment-curvature",
      "Curvature diagram κ(station), 1/km, + turning left; the dashed lines are ±1/R_min.");
    [this.zBox, this.zSvg] = figure("alignment-z",
      "Lateral change of acceleration z = v³ dκ/dl along the route, against the comfort limit.");
    [this.profileBox, this.profileSvg] = figure("alignment-profile",
      "Vertical profile: elevation against station, the grade lines through the VPIs and the vertical curves " +
      "(vertical scale exaggerated).");
    this.tables = html("div", { class: "numbers", id: "alignment-tables" });
    this.charts = html("div", { class: "al-charts" }, [this.planBox, this.kappaBox, this.zBox, this.profileBox,
      this.buildCrossfall()]);  // the cant or superelevation card (alignment-crossfall.js)
    this.content = html("div", { class: "content" }, [this.report, this.charts, this.tables, this.buildTwins()]);
    s.replaceChildren(this.form, this.content);
    this.errors = new ErrorBinder(this.form, this.general);
    this.exports = new ExportButtons(this.exportButtons, this.exportStatus, "route", (format) => this.exportRequest(format));
    this.tooltip = new Tooltip();

    this.wire();
  }

  wire() {
    this.form.addEventListener("submit", (event) => event.preventDefault());
    this.form.addEventListener("input", (event) => {
      const el = event.target;
      if (!el.dataset || !el.dataset.field || el.dataset.structural || !this.spec) return;
      setPath(this.spec, el.dataset.field, readField(el));
      this.changed();
    });
    this.form.addEventListener("change", (event) => {
      const el = event.target;
      if (el === this.fileInput) this.openFile(el.files && el.files[0]);
      else if (el === this.fileChoice) this.chooseAlignment(el.value);
      else if (el.dataset && el.dataset.structural && this.spec) this.structural(el);
    });
    this.form.addEventListener("click", (event) => {
      const button = event.target.closest("button[data-action]");
      if (button && this.spec) this.action(button.dataset.action, Number(button.dataset.index));
    });
    this.openButton.addEventListener("click", () => this.open());
    this.saveToml.addEventListener("click", () => this.save("toml"));
    this.saveJson.addEventListener("click", () => this.save("json"));
    this.exampleButton.addEventListener("click", () => this.loadExample());
    this.linkButton.addEventListener("click", async () => {
      await copyText(location.href);
      say(this.fileStatus, "A link to this alignment is on the clipboard.");
    });
    this.violations.addEventListener("click", (event) => {
      const row = event.target.closest(".violation-row");
      if (row) this.choose(row.dataset.key);
    });
    this.violations.addEventListener("keydown", (event) => {
      const row = event.target.closest(".violation-row");
      if (row && (event.key === "Enter" || event.key === " ")) {
        event.preventDefault();
        this.choose(row.dataset.key);
      }
    });
    for (const [el, kind] of [[this.planSvg, "plan"], [this.kappaSvg, "station"], [this.zSvg, "station"],
      [this.profileSvg, "station"]]) {
      el.addEventListener("pointermove", (event) => this.hover(event, el, kind));
      el.addEventListener("pointerleave", () => this.hover(null));
    }
    this.wirePlan();
    // Redrawn when the plan's width changes (observed on its figure: on a narrow screen .content has no box).
    let width = 0;
    new ResizeObserver(() => {
      const w = this.planBox.clientWidth;
      if (w && Math.abs(w - width) > 1) { width = w; if (this.result) requestAnimationFrame(() => this.draw()); }
    }).observe(this.planBox);
  }

  /** The spec changed: keep it in the URL and lay the route out again. */
  changed() {
    setHashValue("alignment", this.spec);
    this.wait();
    this.request();
  }

  async start() {
    api("/api/families").then((list) => {
      this.families = list;
      if (this.spec) this.renderForm();  // the family selects get the whole list
    }, (error) => {
      if (!(error instanceof ApiError)) throw error;  // the selects keep the spec's values; the layout says why
    });
    serverLimits().then((limits) => this.showDefaults(limits.defaults), (error) => {
      if (!(error instanceof ApiError)) throw error;  // no server: the layout's request says so
    });
    const saved = hashValue("alignment");
    if (isTable(saved)) this.setSpec(saved, { push: false });
    else await this.loadExample();
  }

  setSpec(spec, { push = true } = {}) {
    this.spec = clone(spec);
    this.stashes = new WeakMap();
    this.profileStash = null;
    this.selected = null;
    this.planView = null;
    this.renderForm();
    if (push) setHashValue("alignment", this.spec);
    this.wait();
    this.request();
  }

  /** The view is waiting for a spec (a file, the example): "busy" until it is laid out. */
  wait() {
    this.requested += 1;
    this.section.dataset.state = this.result ? "busy" : "loading";
  }

  /** Nothing more is coming: the state of the last answer again. */
  settle() {
    this.requested += 1;
    this.section.dataset.state = this.error || !this.result ? "invalid" : "ready";
  }

  async loadExample() {
    this.wait();
    try {
      const example = await api("/api/examples/alignment");
      this.setSource(null);
      this.setSpec(example);
      say(this.fileStatus, "The example road at 100 km/h (examples/road_100kmh.toml).");
    } catch (error) {
      this.settle();
      this.fail(error, this.fileStatus);
    }
  }

  async open() {
    const file = await chooseFile(ALIGNMENT_ACCEPT);
    if (file) await this.openFile(file);
  }

  /**
   * Open a File: a spec file (TOML, JSON) through POST /api/spec/parse, or another tool's alignment file
   * (IFC, LandXML) through POST /api/alignment/file.
   */
  async openFile(file) {
    if (!file) return;
    this.wait();
    try {
      if (isAlignmentFile(file.name)) {
        await this.loadAlignmentFile({ name: file.name, data: await base64Bytes(file) });
        return;
      }
      const opened = await parseSpecFile({ name: file.name, text: await file.text() }, "alignment");
      this.setSource(null);
      this.setSpec(opened.spec);
      say(this.fileStatus, `Opened ${opened.name}.`);
    } catch (error) {
      this.settle();
      this.fail(error, this.fileStatus);
    }
  }

  /**
   * Read another tool's file {name, data} (its alignment `name`, default the first) and edit it: the element-wise
   * spec the server reads, with this route's design keys (the file has none), its warnings listed, and a
   * chooser of its alignments when it has several.  A file the server refuses is shown at the file box's
   * control its field names; the route being edited stays.
   */
  async loadAlignmentFile(file, name = null) {
    let answer;
    try {
      answer = await readAlignmentFile(file, name);
    } catch (error) {
      if (!(error instanceof ApiError)) throw error;
      this.settle();
      const shown = this.errors.show({ message: error.message, field: FILE_FIELDS[error.field] ?? "file.data" });
      say(this.fileStatus, `${file.name} could not be opened: ${error.message}`, true);
      return shown;
    }
    const design = {};
    for (const key of DESIGN_KEYS) if (isTable(this.spec) && this.spec[key] !== undefined) design[key] = this.spec[key];
    this.setSource({ name: file.name, data: file.data, names: answer.names, format: answer.format,
      alignment: answer.name, warnings: answer.warnings });
    this.setSpec({ ...answer.spec, ...design });
    const which = answer.names.length > 1
      ? `, alignment ${JSON.stringify(answer.name)} (${answer.names.indexOf(answer.name) + 1} of ${answer.names.length})`
      : "";
    const kept = Object.keys(design).length ? "; the design criteria are kept from the route before" : "";
    say(this.fileStatus, `Opened ${file.name} (${FILE_FORMATS[answer.format] || answer.format}${which})${kept}.`);
    return null;
  }

  /** Another alignment of the open file chosen. */
  chooseAlignment(name) {
    if (this.sourceFile) {
      this.wait();
      this.loadAlignmentFile({ name: this.sourceFile.name, data: this.sourceFile.data }, name);
    }
  }

  async save(syntax) {
    try {
      say(this.fileStatus, `Saved ${await saveSpec(this.spec, syntax, this.spec.name || "alignment")}.`);
    } catch (error) {
      this.fail(error, this.fileStatus);
    }
  }

  /** The body of POST /api/export/alignment for `format`: the spec, and the CSV's setting-out interval. */
  exportRequest(format) {
    const body = { spec: this.spec, format };
    if (format === "csv") {
      const interval = parseNumber(this.intervalInput.value);
      if (interval !== undefined) body.options = { interval };
    }
    return body;
  }

  /** Show an error of a side action (open, save, export) in its status line. */
  fail(error, where) {
    if (!(error instanceof ApiError)) throw error;
    say(where, error.message, true);
  }

  async compute() {
    const asked = this.requested;
    const spec = clone(this.spec);
    try {
      const result = await api("/api/alignment", { spec, samples: 48 });
      this.error = null;
      this.result = result;
      this.resultByElements = byElements(spec);
      this.series = routeSeries(result);
      if (this.selected && !result.checks.violations.some((v) => violationKey(v) === this.selected)) {
        this.selected = null;
      }
      this.draw();
      this.layoutForTwins();  // the polynomial twins of this layout, if they are shown (alignment-twins.js)
    } catch (error) {
      if (!(error instanceof ApiError)) throw error;
      this.error = error;
      this.layoutFailedForTwins();
    }
    this.showError();
    if (asked === this.requested) this.section.dataset.state = this.error ? "invalid" : "ready";
  }

  /** Show this.error next to the input it names (its PI or VPI outlined), or at the top of the form; grey the
   * drawing meanwhile. */
  showError() {
    const error = this.error;
    const stale = Boolean(error) && Boolean(this.result);
    this.charts.classList.toggle("stale", stale);
    this.tables.classList.toggle("stale", stale);
    this.report.classList.toggle("stale", stale);
    this.staleNote.hidden = !stale;
    if (!error) { this.errors.clear(); return; }
    this.errors.show(error);
    if (!this.result) this.placeholder("No layout yet: the spec has an error (see the form).");
  }

  /** Before any valid layout: a note in place of the plan, no other charts, the checks not run. */
  placeholder(text) {
    this.planSvg.setAttribute("viewBox", "0 0 600 80");
    this.planSvg.replaceChildren(svg("text", { x: 300, y: 44, class: "axis-label", "text-anchor": "middle" }, null, text));
    chartData(this.planSvg, null);  // no data drawn: no data table
    this.planLegend.replaceChildren();
    this.zoomControls.hidden = true;
    delete this.planSvg.dataset.domain;
    for (const box of [this.kappaBox, this.zBox, this.profileBox]) box.hidden = true;
    this.report.querySelector(".route-name").textContent = isTable(this.spec) && this.spec.name ? this.spec.name : "route";
    this.status.textContent = "—";
    this.status.className = "badge";
    this.statusNote.textContent = "not checked";
    this.checkNumbers.replaceChildren();
    this.violations.replaceChildren();
    this.violations.hidden = true;
    this.tables.replaceChildren();
  }

  /** Draw the last valid layout: report, plan, station charts, tables, and the highlighted violation. */
  draw() {
    const r = this.result;
    if (!r) return;
    this.kappaBox.hidden = this.zBox.hidden = false;
    this.drawReport(r);
    this.drawPlan(r);
    this.drawStationCharts(r);
    this.drawTables(r);
    this.drawCrossfall(r);
    this.drawHighlight();
  }

  /** The Chart of an svg, as wide in the viewBox as on the screen (text at its CSS size). */
  chart(el, height, margin = MARGIN) {
    const width = Math.max(360, Math.round(el.getBoundingClientRect().width || this.lastWidth || 900));
    this.lastWidth = width;
    let chart = this.svgCharts.get(el);
    if (!chart) {
      chart = new Chart(el, { width, height, margin });
      this.svgCharts.set(el, chart);
    } else {
      chart.margin = margin;
      chart.resize(width, height);
    }
    return chart;
  }
}

// The methods of the other concerns (their modules' classes hold no state of their own).
for (const part of [FormPart, PlanPart, StationPart, ReportPart, TwinPart, CrossfallPart]) {
  for (const name of Object.getOwnPropertyNames(part.prototype)) {
    if (name !== "constructor") Object.defineProperty(AlignmentView.prototype, name,
      Object.getOwnPropertyDescriptor(part.prototype, name));
  }
}
