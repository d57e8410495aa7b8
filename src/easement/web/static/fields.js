// easement web page: the form fields of both views — what a typed value means, one renderer of an input and
// its error slot, and one binder that puts an API error next to the input it names.
//
// A field is an input (or select) whose data-field is a spec path ("delta", "start.angle", "pi[1].radius",
// "profile.vpi[2].station") and whose data-kind says how its text is read (number, whole, radius, station,
// choice, text, checkbox).  Its error slot is a live region (.field-error, data-error-for = the same path) that
// the input names in aria-describedby, so that a screen reader reads the error with the input and announces
// it when it appears.  The server's 422 answers carry the spec path of the input at fault as `field`
// (easement.web.app); ErrorBinder finds the input by it: no message text is ever parsed.
import { html } from "./common.js";

// ---------------------------------------------------------------- numbers
/** A plain decimal number (after normalise): 12, -0.5, .25, 1e-3. */
const NUMBER = /^[-+]?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$/i;
/** A station km+mmm.mmm, as easement.alignment.stationing.parse_station reads it: three digits after "+". */
const STATION = /^\s*([+-]?)(\d+)\+(\d{3})(\.\d*)?\s*$/;
/** A station as plain metres, as parse_station reads it (no exponent). */
const PLAIN_STATION = /^\s*[+-]?(\d+(\.\d*)?|\.\d+)\s*$/;
const INFINITE = /^[+-]?(inf|infinity|∞)$/i;

/** Typed text as the parsers see it: trimmed, every U+2212 minus made "-", a decimal comma made a point. */
export function normalise(text) {
  return String(text).trim().replace(/\u2212/g, "-").replace(",", ".");
}

/**
 * The spec value of a typed number: a Number, "inf" / "-inf" for an infinite radius (`radius`), undefined for
 * empty text, or the text itself where it is no number (or no whole number, with `whole`): the server then
 * says what is wrong with it, next to the field.
 *
 * Accepts "," as the decimal mark ("12,5") and U+2212 as the minus sign ("−995").
 */
export function parseNumber(text, { radius = false, whole = false } = {}) {
  const raw = String(text).trim();
  const t = normalise(raw);
  if (t === "") return undefined;
  if (radius && INFINITE.test(t)) return t.startsWith("-") ? "-inf" : "inf";
  if (!NUMBER.test(t)) return raw;
  const value = Number(t);
  if (whole && !Number.isInteger(value)) return raw;
  return value;
}

/**
 * A station of the spec (a number of m, or the text km+mmm.mmm) in metres, or NaN; the rules of
 * easement.alignment.stationing.parse_station (a leading "-" makes the whole station negative), after
 * normalise.
 */
export function stationMetres(value) {
  if (typeof value === "number") return value;
  if (typeof value !== "string") return NaN;
  const t = normalise(value);
  const m = STATION.exec(t);
  if (m) {
    const metres = 1000 * Number(m[2]) + Number(m[3] + (m[4] || ""));
    return m[1] === "-" ? -metres : metres;
  }
  return PLAIN_STATION.test(t) ? Number(t) : NaN;
}

/**
 * The spec value of a typed station: a Number for a number of metres, the text km+mmm.mmm (normalised, as the
 * spec files write it) for a station, undefined for empty text, else the text itself (the server explains).
 */
export function parseStation(text) {
  const value = parseNumber(text);
  if (value === undefined || typeof value === "number") return value;
  const t = normalise(text);
  return STATION.test(t) ? t : value;
}

/** The spec value a field holds, read by its data-kind. */
export function readField(el) {
  if (el.type === "checkbox") return el.checked;
  switch (el.dataset.kind) {
    case "choice": case "text": return el.value;
    case "station": return parseStation(el.value);
    case "radius": return parseNumber(el.value, { radius: true });
    case "whole": return parseNumber(el.value, { whole: true });
    default: return parseNumber(el.value);
  }
}

/** A spec value as a field shows it ("" for none). */
export function fieldText(value) {
  return value === undefined || value === null ? "" : String(value);
}

// ----------------------------------------------------------------- render
let uid = 0;

/**
 * One field of a spec path: its control and its error slot, linked by aria-describedby.
 *
 * @param {string} path - the spec path (data-field, and data-error-for of the slot).
 * @param {object} options - `label` (aria-label, for a field without a <label>), `kind` (number, whole,
 *   radius, station, text, choice, checkbox), `options` ([[value, text], ...] of a choice: a <select>), `value`
 *   (the spec value shown), `id`, `placeholder`, `attrs` (more attributes of the control).
 * @returns {{el: HTMLElement, error: HTMLElement}} the control and its slot, for the caller to place.
 */
export function field(path, { label = null, kind = "number", options = null, value = undefined, id = null,
  placeholder = null, attrs = {} } = {}) {
  const name = id || `field-${++uid}`;
  const common = {
    id: name, "data-field": path, "data-kind": kind, "aria-label": label, "aria-describedby": `${name}-error`,
    ...attrs,
  };
  let el;
  if (options) {
    el = html("select", common, options.map(([v, text]) => html("option", { value: v }, [], text)));
    const current = fieldText(value);
    el.value = current;
    if (el.selectedIndex < 0 && current !== "") {  // a value the list does not know: kept, the server explains
      el.appendChild(html("option", { value: current }, [], current));
      el.value = current;
    }
  } else if (kind === "checkbox") {
    el = html("input", { type: "checkbox", ...common });
    el.checked = value === true;
  } else {
    el = html("input", {
      ...common, placeholder, spellcheck: "false",
      inputmode: kind === "text" ? null : kind === "whole" ? "numeric" : "decimal",
    });
    el.value = fieldText(value);
  }
  return { el, error: errorSlot(path, `${name}-error`) };
}

/** The error slot of spec path `path`: a live region, named by its input's aria-describedby (= `id`). */
export function errorSlot(path, id = `field-${++uid}-error`) {
  return html("span", { class: "field-error", id, "data-error-for": path, "aria-live": "polite" });
}

/** A <label> holding a text and a control (the control's accessible name is the text). */
export function labelled(text, el, cls = null) {
  el.removeAttribute("aria-label");
  return html("label", { class: cls }, [html("span", {}, [], text), el]);
}

// ----------------------------------------------------------------- errors
/**
 * Places an API error next to the input its `field` names, or in the form's general error box.
 *
 * The input is the one whose data-field is the field (after `aliases`, the spec paths a view shows in another
 * input: the designer's `start.curvature` is its radius input); a field no enabled input holds goes to the
 * general box.  Elements with a data-error-scope that is the field or a table above it ("pi[1]" for
 * "pi[1].entry.length") are outlined (.row-invalid): the PI or VPI at fault, whichever input holds the message.
 */
export class ErrorBinder {
  /**
   * @param {HTMLElement} form - where the fields are.
   * @param {HTMLElement} general - the general error box (hidden when empty).
   * @param {object} aliases - spec path → the data-field that shows it.
   */
  constructor(form, general, aliases = {}) {
    this.form = form;
    this.general = general;
    this.aliases = aliases;
  }

  /** Remove every error shown. */
  clear() {
    for (const el of this.form.querySelectorAll(".invalid")) {
      el.classList.remove("invalid");
      el.removeAttribute("aria-invalid");
    }
    for (const el of this.form.querySelectorAll(".field-error")) el.textContent = "";
    for (const el of this.form.querySelectorAll(".row-invalid")) el.classList.remove("row-invalid");
    this.general.hidden = true;
    this.general.textContent = "";
  }

  /** The enabled input that shows spec path `path`, or null. */
  input(path) {
    if (!path) return null;
    const name = this.aliases[path] ?? path;
    const el = this.form.querySelector(`[data-field="${CSS.escape(name)}"]`);
    return el && !el.disabled ? el : null;
  }

  /** Show `error` (an ApiError, or {message, field}) alone: where it went, the input or the general box. */
  show(error) {
    this.clear();
    const input = this.input(error.field);
    const slot = input && document.getElementById(input.getAttribute("aria-describedby"));
    for (const el of this.form.querySelectorAll("[data-error-scope]")) {
      if (error.field && within(error.field, el.dataset.errorScope)) el.classList.add("row-invalid");
    }
    if (slot) {
      input.classList.add("invalid");
      input.setAttribute("aria-invalid", "true");
      slot.textContent = error.message;
      return input;
    }
    this.general.textContent = error.message;
    this.general.hidden = false;
    return this.general;
  }
}

/** Whether spec path `path` is `scope` or lies inside it ("pi[1].entry.length" inside "pi[1]"). */
export function within(path, scope) {
  return path === scope || path.startsWith(`${scope}.`) || path.startsWith(`${scope}[`);
}
