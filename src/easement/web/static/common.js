// easement web designer: helpers shared by the transition designer and the alignment view.
// SVG charts (linear scales, ticks, axes), number formatting, the JSON API, downloads, the URL state, and what
// became of an export button's press (its status line; the formats this server cannot write, marked on their buttons).

export const SVG_NS = "http://www.w3.org/2000/svg";

/** Create an SVG element with attributes (and text), appended to parent if given. */
export function svg(tag, attrs = {}, parent = null, text = null) {
  const el = document.createElementNS(SVG_NS, tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v !== null && v !== undefined) el.setAttribute(k, String(v));
  }
  if (text !== null) el.textContent = text;
  if (parent) parent.appendChild(el);
  return el;
}

/** Create an HTML element with attributes, children and text. */
export function html(tag, attrs = {}, children = [], text = null) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === null || v === undefined || v === false) continue;
    if (k === "class") el.className = v;
    else if (k.startsWith("on")) el.addEventListener(k.slice(2), v);
    else el.setAttribute(k, v === true ? "" : String(v));
  }
  for (const c of children) if (c) el.appendChild(typeof c === "string" ? document.createTextNode(c) : c);
  if (text !== null) el.textContent = text;
  return el;
}

// ---------------------------------------------------------------- numbers
/** A number for display: fixed decimals, a real minus sign, "∞" for infinite radii. */
export function fmt(value, decimals = 3) {
  if (value === "inf" || value === Infinity) return "∞";
  if (value === "-inf" || value === -Infinity) return "−∞";
  if (value === null || value === undefined || Number.isNaN(value)) return "–";
  const text = Number(value).toFixed(decimals);
  return (/^-0\.?0*$/.test(text) ? text.slice(1) : text).replace("-", "−");
}

/** A number in a few significant digits (ticks, coefficients). */
export function fmtSig(value, digits = 4) {
  if (!Number.isFinite(value)) return fmt(value);
  if (value === 0) return "0";
  const a = Math.abs(value);
  const text = a >= 1e-3 && a < 1e6 ? String(Number(value.toPrecision(digits))) : value.toExponential(digits - 1);
  return text.replace("-", "−");
}

/** A station in metres as km+mmm.mmm (2+500.000). */
export function fmtStation(metres, decimals = 3) {
  const sign = metres < 0 ? "−" : "";
  const m = Math.abs(metres);
  let km = Math.floor(m / 1000);
  let rest = (m - 1000 * km).toFixed(decimals);
  if (Number(rest) >= 1000) { km += 1; rest = (0).toFixed(decimals); }
  const [whole, frac] = rest.split(".");
  return `${sign}${km}+${whole.padStart(3, "0")}${frac !== undefined ? "." + frac : ""}`;
}

/** Round tick values covering [lo, hi], about `count` of them. */
export function niceTicks(lo, hi, count = 6) {
  if (!(hi > lo)) return [lo];
  const raw = (hi - lo) / Math.max(1, count);
  const power = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 2.5, 5, 10].map((f) => f * power).find((s) => s >= raw) || 10 * power;
  const ticks = [];
  for (let t = Math.ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step) {
    ticks.push(Math.abs(t) < 1e-12 * step ? 0 : t);
  }
  return ticks;
}

/** [lo, hi] of finite values, padded by `pad` of the range (or by 1 if the range is zero). */
export function extent(values, pad = 0.05) {
  let lo = Infinity, hi = -Infinity;
  for (const v of values) if (Number.isFinite(v)) { if (v < lo) lo = v; if (v > hi) hi = v; }
  if (!Number.isFinite(lo)) return [0, 1];
  const span = hi - lo || Math.max(Math.abs(hi), 1);
  return [lo - pad * span, hi + pad * span];
}

// ------------------------------------------------------------------ charts
/**
 * A chart in an <svg>: linear scales from data units to pixels, axes with ticks and labels, and layers.
 * The svg's viewBox is its pixel size, so drawings scale with the page. Each grid line carries its axis and
 * data value (data-axis, data-value), so the scales can be read back from the drawing.
 */
export class Chart {
  constructor(el, { width = 900, height = 360, margin = { top: 16, right: 20, bottom: 42, left: 64 } } = {}) {
    this.el = el;
    this.width = width;
    this.height = height;
    this.margin = margin;
    el.setAttribute("viewBox", `0 0 ${width} ${height}`);
    el.setAttribute("preserveAspectRatio", "xMidYMid meet");
    this.domain = [0, 1, 0, 1];
  }

  get inner() {
    const m = this.margin;
    return { x0: m.left, x1: this.width - m.right, y0: m.top, y1: this.height - m.bottom };
  }

  /** Set the data ranges; with equal=true, widen one of them so one metre is as long in x as in y. */
  setDomain(x0, x1, y0, y1, equal = false) {
    if (equal) {
      const i = this.inner;
      const sx = (x1 - x0) / (i.x1 - i.x0), sy = (y1 - y0) / (i.y1 - i.y0);
      if (sx > sy) { const c = (y0 + y1) / 2, h = sx * (i.y1 - i.y0) / 2; y0 = c - h; y1 = c + h; }
      else { const c = (x0 + x1) / 2, w = sy * (i.x1 - i.x0) / 2; x0 = c - w; x1 = c + w; }
    }
    this.domain = [x0, x1, y0, y1];
  }

  x(v) { const [a, b] = this.domain, i = this.inner; return i.x0 + (v - a) / (b - a) * (i.x1 - i.x0); }
  y(v) { const [, , a, b] = this.domain, i = this.inner; return i.y1 - (v - a) / (b - a) * (i.y1 - i.y0); }

  /** Data coordinates of a mouse or pointer event on the chart. */
  invert(event) {
    const point = this.el.createSVGPoint();
    point.x = event.clientX;
    point.y = event.clientY;
    const p = point.matrixTransform(this.el.getScreenCTM().inverse());
    const [a, b, c, d] = this.domain, i = this.inner;
    return [a + (p.x - i.x0) / (i.x1 - i.x0) * (b - a), c + (i.y1 - p.y) / (i.y1 - i.y0) * (d - c)];
  }

  /** Remove everything and draw the frame, grid, ticks and axis labels. */
  reset({ xlabel = "", ylabel = "", xfmt = fmtSig, yfmt = fmtSig, xticks = 8, yticks = 6 } = {}) {
    this.el.replaceChildren();
    const i = this.inner;
    const defs = svg("defs", {}, this.el);
    const clip = svg("clipPath", { id: `${this.el.id}-clip` }, defs);
    svg("rect", { x: i.x0, y: i.y0, width: i.x1 - i.x0, height: i.y1 - i.y0 }, clip);
    const axes = svg("g", { class: "axes" }, this.el);
    svg("rect", { x: i.x0, y: i.y0, width: i.x1 - i.x0, height: i.y1 - i.y0, class: "frame" }, axes);
    const [x0, x1, y0, y1] = this.domain;
    for (const t of niceTicks(x0, x1, xticks)) {
      const px = this.x(t);
      svg("line", { x1: px, x2: px, y1: i.y0, y2: i.y1, class: "grid", "data-axis": "x", "data-value": t }, axes);
      svg("text", { x: px, y: i.y1 + 16, class: "tick", "text-anchor": "middle" }, axes, xfmt(t));
    }
    for (const t of niceTicks(y0, y1, yticks)) {
      const py = this.y(t);
      svg("line", { x1: i.x0, x2: i.x1, y1: py, y2: py, class: t === 0 ? "grid zero" : "grid", "data-axis": "y",
        "data-value": t }, axes);
      svg("text", { x: i.x0 - 6, y: py + 4, class: "tick", "text-anchor": "end" }, axes, yfmt(t));
    }
    svg("text", { x: (i.x0 + i.x1) / 2, y: this.height - 6, class: "axis-label", "text-anchor": "middle" },
      axes, xlabel);
    svg("text", { x: 14, y: (i.y0 + i.y1) / 2, class: "axis-label", "text-anchor": "middle",
      transform: `rotate(-90 14 ${(i.y0 + i.y1) / 2})` }, axes, ylabel);
    this.plot = svg("g", { class: "plot", "clip-path": `url(#${this.el.id}-clip)` }, this.el);
    this.overlay = svg("g", { class: "overlay" }, this.el);
    return this;
  }

  /** A polyline through data points [[x, y], ...] (NaN breaks it), in the clipped plot layer. */
  line(points, attrs = {}, parent = this.plot) {
    let d = "", pen = false;
    for (const [u, v] of points) {
      if (!Number.isFinite(u) || !Number.isFinite(v)) { pen = false; continue; }
      d += `${pen ? "L" : "M"}${this.x(u).toFixed(2)},${this.y(v).toFixed(2)}`;
      pen = true;
    }
    return svg("path", { d, fill: "none", ...attrs }, parent);
  }

  /** A horizontal line across the plot at data y. */
  hline(v, attrs = {}) {
    const i = this.inner;
    return svg("line", { x1: i.x0, x2: i.x1, y1: this.y(v), y2: this.y(v), ...attrs }, this.plot);
  }

  /** A vertical line across the plot at data x. */
  vline(u, attrs = {}) {
    const i = this.inner;
    return svg("line", { x1: this.x(u), x2: this.x(u), y1: i.y0, y2: i.y1, ...attrs }, this.plot);
  }

  /** A circle marker at data (u, v) with a hover title. */
  dot(u, v, r, attrs = {}, title = null, parent = this.overlay) {
    const c = svg("circle", { cx: this.x(u), cy: this.y(v), r, ...attrs }, parent);
    if (title) svg("title", {}, c, title);
    return c;
  }

  /** A text label at data (u, v), offset in pixels. */
  label(u, v, text, { dx = 6, dy = -6, anchor = "start", cls = "label" } = {}, parent = this.overlay) {
    return svg("text", { x: this.x(u) + dx, y: this.y(v) + dy, "text-anchor": anchor, class: cls }, parent, text);
  }
}

// --------------------------------------------------------------------- API
/** An error answered by the API: status, one-line message, and the spec field it names (or null). */
export class ApiError extends Error {
  constructor(status, message, field) {
    super(message);
    this.status = status;
    this.field = field;
  }
}

async function failure(response) {
  let message = `${response.status} ${response.statusText}`, field = null;
  try {
    const body = await response.json();
    message = body.message || message;
    field = body.field || null;
  } catch (_) { /* not JSON */ }
  return new ApiError(response.status, message, field);
}

/** POST (or GET without body) JSON to the API; the parsed answer, or throws ApiError. */
export async function api(path, body = undefined, { signal } = {}) {
  let response;
  try {
    response = await fetch(path, body === undefined ? { signal } : {
      method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body), signal,
    });
  } catch (error) {
    if (error.name === "AbortError") throw error;
    throw new ApiError(0, "the easement server does not answer (is `easement serve` still running?)", null);
  }
  if (!response.ok) throw await failure(response);
  return response.json();
}

/** POST JSON to an API endpoint that answers with a file, and save the file in the browser. */
export async function download(path, body) {
  const response = await fetch(path, {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
  });
  if (!response.ok) throw await failure(response);
  const disposition = response.headers.get("Content-Disposition") || "";
  const name = (/filename="([^"]+)"/.exec(disposition) || [null, "download"])[1];
  saveBlob(await response.blob(), name);
  return name;
}

/** Save a Blob as a file called name. */
export function saveBlob(blob, name) {
  const url = URL.createObjectURL(blob);
  const a = html("a", { href: url, download: name });
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** Ask the user for a file and read it as text: {name, text}, or null if cancelled. */
export function openTextFile(accept) {
  return new Promise((resolve) => {
    const input = html("input", { type: "file", accept, class: "hidden-file" });
    input.addEventListener("change", async () => {
      const file = input.files && input.files[0];
      input.remove();
      resolve(file ? { name: file.name, text: await file.text() } : null);
    });
    document.body.appendChild(input);
    input.click();
  });
}

// --------------------------------------------------------------- URL state
/** JSON → URL-safe base64 of its UTF-8 bytes. */
export function encodeState(value) {
  const bytes = new TextEncoder().encode(JSON.stringify(value));
  let binary = "";
  for (const b of bytes) binary += String.fromCharCode(b);
  return btoa(binary).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "");
}

/** The inverse of encodeState; null if the text is not a state. */
export function decodeState(text) {
  try {
    const b64 = text.replace(/-/g, "+").replace(/_/g, "/");
    const binary = atob(b64 + "=".repeat((4 - (b64.length % 4)) % 4));
    const bytes = Uint8Array.from(binary, (c) => c.charCodeAt(0));
    return JSON.parse(new TextDecoder().decode(bytes));
  } catch (_) {
    return null;
  }
}

/** Read one key of the URL hash (#design=...&alignment=...). */
export function hashValue(key) {
  const params = new URLSearchParams(location.hash.slice(1));
  const text = params.get(key);
  return text === null ? null : decodeState(text);
}

/** Write one key of the URL hash without adding a history entry. */
export function setHashValue(key, value) {
  const params = new URLSearchParams(location.hash.slice(1));
  if (value === null) params.delete(key);
  else params.set(key, encodeState(value));
  history.replaceState(null, "", `${location.pathname}${location.search}#${params.toString()}`);
}

/** Run fn at most once per animation frame, with the latest arguments; and at most one call in flight. */
export function latestOnly(fn) {
  let running = false, pending = null;
  async function pump() {
    if (running || pending === null) return;
    const args = pending;
    pending = null;
    running = true;
    try { await fn(...args); } finally { running = false; if (pending !== null) requestAnimationFrame(pump); }
  }
  return (...args) => { pending = args; requestAnimationFrame(pump); };
}

/** Copy text to the clipboard (falls back to a hidden textarea where the Clipboard API is refused). */
export async function copyText(text) {
  try {
    await navigator.clipboard.writeText(text);
  } catch (_) {
    const area = html("textarea", { class: "hidden-file" });
    area.value = text;
    document.body.appendChild(area);
    area.select();
    document.execCommand("copy");
    area.remove();
  }
}

// ---------------------------------------------------------- export buttons
/** Formats this server cannot write, learnt from its 501 answers: format → the server's reason. */
const unavailableFormats = new Map();

/** Mark the export buttons (elements with data-format) under root whose format the server cannot write. */
export function markUnavailable(root = document) {
  for (const button of root.querySelectorAll("button[data-format]")) {
    const reason = unavailableFormats.get(button.dataset.format);
    if (!reason || button.classList.contains("unavailable")) continue;
    button.classList.add("unavailable");
    button.title = reason;
    button.setAttribute("aria-description", reason);
    button.appendChild(html("span", { class: "why" }, [], " — not on this server"));
  }
}

/**
 * Say what became of pressing the export button of `format`: `text` in the status line beside the buttons,
 * whose fieldset is scrolled into view.
 *
 * With `error` (an ApiError) the line is a warning; an answer 501 (the server lacks the format's optional
 * library) also marks every button of that format on the page, with the server's reason.
 */
export function exportOutcome(status, format, text, error = null) {
  status.classList.toggle("warn", error !== null);
  status.textContent = text;
  if (error && error.status === 501) {
    unavailableFormats.set(format, error.message);
    markUnavailable();
  }
  (status.closest("fieldset") || status).scrollIntoView({ block: "nearest" });
}
