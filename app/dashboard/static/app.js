// Fairway dashboard: vanilla JavaScript over the /v1 API (docs/dashboard.md).
// Every request carries the X-API-Key the user typed (sessionStorage only).
// Text from the API is inserted with textContent, never as HTML.
"use strict";

(function () {
  const KEY_STORE = "fairway.apiKey";
  const POLL_MS = 2000;
  // a study queued this long with none running means no worker; ?queued_warn_s=N overrides (tests)
  const QUEUED_WARN_S = Number(new URLSearchParams(location.search).get("queued_warn_s")) || 30;
  const KNOT_M_S = 1852 / 3600;
  const TERMINAL = ["succeeded", "failed", "cancelled"];

  const $ = (sel) => document.querySelector(sel);
  const el = (tag, props, ...kids) => {
    const n = document.createElement(tag);
    Object.assign(n, props || {});
    for (const k of kids) n.append(k);
    return n;
  };

  let apiKey = sessionStorage.getItem(KEY_STORE) || "";
  let pollTimer = null;
  let current = null; // the study shown on the result page
  let currentCampaign = null; // the campaign shown on the campaign page
  let campaignItems = []; // the last campaign list page
  let currentTransit = null; // the transit plan shown on the plan page
  let transitItems = []; // the last transit-plan list page
  const blobUrls = new Set();
  let plotRequests = 0; // tickets of figure requests
  let redraws = 0; // generations of the speed form

  // ---------------------------------------------------------------- API
  async function api(path, opts = {}) {
    const headers = Object.assign({ "X-API-Key": apiKey }, opts.headers || {});
    return fetch(path, Object.assign({}, opts, { headers }));
  }

  async function problemOf(resp) {
    try { return await resp.json(); } catch (e) { return { detail: resp.status + " " + resp.statusText }; }
  }

  function serverNow(resp) {
    const d = resp.headers.get("Date");
    const t = d ? Date.parse(d) : NaN;
    return Number.isFinite(t) ? t : Date.now();
  }

  // ---------------------------------------------------------------- banner
  function banner(text) {
    const b = $("#banner");
    if (text) { b.textContent = text; b.hidden = false; } else { b.textContent = ""; b.hidden = true; }
  }

  // ---------------------------------------------------------------- sign in
  async function signIn(key) {
    apiKey = key.trim();
    const err = $("#apikey-err");
    err.textContent = "";
    if (!apiKey) { err.textContent = "Enter a key."; $("#apikey").focus(); return false; }
    let resp;
    try { resp = await api("/v1/squat-studies?page_size=1"); } catch (e) {
      err.textContent = "The service does not answer: " + e.message; return false;
    }
    if (resp.status === 401) {
      err.textContent = "This key is not valid (unknown or revoked).";
      $("#apikey").setAttribute("aria-invalid", "true");
      $("#apikey").focus();
      return false;
    }
    sessionStorage.setItem(KEY_STORE, apiKey);
    $("#apikey").removeAttribute("aria-invalid");
    $("#apikey").value = "";
    $("#signin").hidden = true;
    $("#app").hidden = false;
    $("#signout").hidden = false;
    await loadVessels();
    startPolling();
    route();
    return true;
  }

  function signOut() {
    sessionStorage.removeItem(KEY_STORE);
    apiKey = "";
    stopPolling();
    $("#app").hidden = true;
    $("#signout").hidden = true;
    $("#signin").hidden = false;
    banner("");
    history.replaceState(null, "", "/");
    $("#apikey").focus();
  }

  // ---------------------------------------------------------------- vessels
  async function loadVessels() {
    const catalogue = [], mine = [];
    try {
      const r = await api("/v1/catalogue/vessels");
      if (r.ok) for (const v of (await r.json()).items) catalogue.push([v.name, v.name]);
      const r2 = await api("/v1/vessels?source=organisation&page_size=100");
      if (r2.ok) for (const v of (await r2.json()).items) mine.push([v.id, v.name || v.id]);
    } catch (e) { /* the forms still work with what loaded */ }
    for (const [sel, fallback] of [[$("#f-vessel"), "mega-jumbo"], [$("#c-vessel"), "fishing-24"]]) {
      const keep = sel.value || fallback;
      sel.replaceChildren();
      for (const [label, items] of [["Catalogue", catalogue], ["Your vessels", mine]]) {
        if (!items.length) continue;
        const g = el("optgroup", { label });
        for (const [value, text] of items) g.append(el("option", { value, textContent: text }));
        sel.append(g);
      }
      if ([...sel.options].some((o) => o.value === keep)) sel.value = keep;
    }
  }

  // ---------------------------------------------------------------- list + health
  function fmtTime(iso) {
    return iso ? iso.replace("T", " ").replace(/\.\d+/, "").replace(/(Z|\+00:00)$/, "") : "";
  }

  function progressCell(job, unit = "offsets") {
    const done = job.progress.done, total = job.progress.total || 1;
    const p = el("progress", { max: total, value: done });
    p.setAttribute("aria-label", `${done} of ${job.progress.total} ${unit} done`);
    return el("td", {}, p, el("span", { className: "progress-text", textContent: ` ${done}/${job.progress.total}` }));
  }

  function statusCell(job) {
    const s = el("span", { className: "status status-" + job.status, textContent: job.status });
    const td = el("td", {}, s);
    if (job.status === "failed" && job.error) td.append(el("div", { className: "help", textContent: job.error }));
    return td;
  }

  // The list is redrawn every POLL_MS: a keyboard user's focus on a row's button moves to the new one.
  function focusedRow(tbody) {
    const a = document.activeElement;
    const id = a && tbody.contains(a) ? a.closest("tr").dataset.id : null;
    return () => {
      const b = id && [...tbody.rows].find((r) => r.dataset.id === id);
      if (b && b.querySelector("button")) b.querySelector("button").focus();
    };
  }

  // One job list's rows: its cells (after the time), its progress unit, the page it opens.
  function renderJobRows(tbody, items, { cells, unit, label, hash }) {
    const refocus = focusedRow(tbody);
    tbody.replaceChildren();
    for (const job of items) {
      const req = job.request || {};
      const open = el("button", { type: "button", className: "secondary small", textContent: "Open" });
      open.setAttribute("aria-label", `Open ${label(req)} created ${fmtTime(job.created_at)}`);
      open.addEventListener("click", () => { location.hash = hash + job.id; });
      const tr = el("tr", {},
        el("td", { textContent: fmtTime(job.created_at) }),
        ...cells(req).map((text) => el("td", { textContent: text })),
        statusCell(job), progressCell(job, unit), el("td", {}, open));
      tr.dataset.id = job.id;
      tr.dataset.status = job.status;
      tbody.append(tr);
    }
    refocus();
  }

  async function refreshList() {
    let resp, health;
    try {
      [resp, health] = await Promise.all([api("/v1/squat-studies?page_size=50"), fetch("/healthz")]);
    } catch (e) { banner("The service does not answer (" + e.message + "). Is \u201cfairway serve\u201d running?"); return; }
    if (resp.status === 401) { signOut(); $("#apikey-err").textContent = "Your key is no longer valid."; return; }
    if (!resp.ok) { banner("Listing studies failed: " + (await problemOf(resp)).detail); return; }
    const page = await resp.json();
    const now = serverNow(resp);
    renderJobRows($("#studies tbody"), page.items, {
      cells: (req) => [req.vessel || "", (req.offsets_m || []).join(", ") + " m"],
      unit: "offsets", label: (req) => `study of ${req.vessel}`, hash: "#study/",
    });
    $("#studies-empty").hidden = page.items.length > 0;
    $("#studies-updated").textContent = "Updated " + new Date(now).toISOString().slice(11, 19) + " UTC";

    await refreshCampaigns();
    await refreshTransits();
    const everything = page.items.concat(campaignItems, transitItems);
    // health: /healthz 503, or work waiting in the queue with nothing running
    let warning = "";
    if (health.status !== 200) {
      const p = await problemOf(health);
      warning = "The service is unhealthy: " + (p.detail || health.status) +
        ". Studies and campaigns cannot run until the database and the broker answer.";
    } else {
      const h = await health.json().catch(() => ({}));
      const w = h.workers || {};
      const stuck = everything.filter((j) => j.status === "queued" &&
        (now - Date.parse(j.created_at)) / 1000 > QUEUED_WARN_S);
      const running = everything.some((j) => j.status === "running");
      if (h.status === "degraded") {
        warning = "No worker is running (none has sent a heartbeat lately): studies and campaigns wait in " +
          "the queue until one starts. Start one with \u201cfairway worker\u201d (\u201cfairway serve\u201d " +
          "starts one and restarts it if it dies).";
      } else if (h.status === "warming up") {
        warning = `The ${w.warming === 1 ? "worker is" : w.warming + " workers are"} warming up (compiling the ` +
          "solver once after an install): the first study starts when that is done, within a minute or two.";
      } else if (stuck.length && !running) {
        warning = `No worker seems to be running: ${stuck.length} ${stuck.length === 1 ? "job has" : "jobs have"} ` +
          `waited more than ${QUEUED_WARN_S} s in the queue and none is running. Start one with ` +
          "\u201cfairway worker\u201d (or run the service with \u201cfairway serve\u201d, which starts a worker).";
      }
    }
    banner(warning);
    if (currentCampaign && !TERMINAL.includes(currentCampaign.status)) {
      const row = campaignItems.find((j) => j.id === currentCampaign.id);
      if (row && row.status !== currentCampaign.status) showCampaign(currentCampaign.id);
      else if (row) renderCampaignHead(Object.assign({}, currentCampaign, { progress: row.progress, status: row.status }));
    }
    if (currentTransit && !TERMINAL.includes(currentTransit.status)) {
      const row = transitItems.find((j) => j.id === currentTransit.id);
      if (row && row.status !== currentTransit.status) showTransit(currentTransit.id);
      else if (row) renderTransitHead(Object.assign({}, currentTransit, { progress: row.progress, status: row.status }));
    }
    if (current && !TERMINAL.includes(current.status)) {
      const row = page.items.find((j) => j.id === current.id);
      if (row && row.status !== current.status) showStudy(current.id);
      else if (row) renderSummary(Object.assign({}, current, { progress: row.progress, status: row.status }));
    }
  }

  function nCells(req) {
    let n = 0;
    for (const t of req.tables || []) n += (t.loadings_kg_m || []).length * (t.sea_states || []).length;
    return n * (req.headings_deg || []).length;
  }

  async function refreshCampaigns() {
    try {
      const r = await api("/v1/seakeeping-campaigns?page_size=50");
      if (!r.ok) { campaignItems = []; $("#campaigns-box").hidden = true; return; }
      const page = await r.json();
      campaignItems = page.items;
      renderJobRows($("#campaigns tbody"), page.items, {
        cells: (req) => [req.name || "", req.vessel || "", String(nCells(req))],
        unit: "realisations", label: (req) => `campaign ${req.name || ""} of ${req.vessel}`, hash: "#campaign/",
      });
      $("#campaigns-empty").hidden = page.items.length > 0;
      $("#campaigns-box").hidden = false;
    } catch (e) { campaignItems = []; $("#campaigns-box").hidden = true; }
  }

  async function refreshTransits() {
    try {
      const r = await api("/v1/transit-plans?page_size=50");
      if (!r.ok) { transitItems = []; $("#transits-box").hidden = true; return; }
      const page = await r.json();
      transitItems = page.items;
      renderJobRows($("#transits tbody"), page.items, {
        cells: (req) => [req.name || "", req.vessel || "", String((req.route || []).length),
          fmtTime((req.departures || {}).start_utc)],
        unit: "legs", label: (req) => `transit plan ${req.name || ""} of ${req.vessel}`, hash: "#transit/",
      });
      $("#transits-empty").hidden = page.items.length > 0;
      $("#transits-box").hidden = false;
    } catch (e) { transitItems = []; $("#transits-box").hidden = true; }
  }

  function startPolling() { stopPolling(); refreshList(); pollTimer = setInterval(refreshList, POLL_MS); }
  function stopPolling() { if (pollTimer) clearInterval(pollTimer); pollTimer = null; }

  // ---------------------------------------------------------------- submit
  function number(text) {
    const t = String(text).trim();
    if (t === "") return null;
    if (t.toLowerCase() === "inf") return "inf";
    const v = Number(t);
    return Number.isFinite(v) ? v : t; // a non-number goes to the API, which names the field
  }

  function clearErrors(form) {
    for (const p of form.querySelectorAll(".field-error")) p.textContent = "";
    for (const i of form.querySelectorAll("[aria-invalid]")) i.removeAttribute("aria-invalid");
  }

  // The error element of a field: "err-canal.width_m" itself, else its nearest parent that the form
  // shows ("offsets_m.2" -> the offsets, as "offset 3: ..."; "sea_states.1.hs_m" -> "sea state 2, hs_m: ...").
  function errorTarget(prefix, field) {
    const parts = field.split(".");
    for (let n = parts.length; n > 0; n--) {
      const target = document.getElementById(prefix + parts.slice(0, n).join("."));
      if (!target) continue;
      const rest = parts.slice(n);
      let label = "";
      if (rest.length && /^\d+$/.test(rest[0])) {
        label = `${target.dataset.item || "entry"} ${Number(rest[0]) + 1}`;
        rest.shift();
      }
      if (rest.length) label += (label ? ", " : "") + rest.join(".");
      return [target, label ? label + ": " : ""];
    }
    return [null, ""];
  }

  function showErrors(form, problem, prefix = "err-", formErr = "#form-err") {
    let first = null;
    const rest = [];
    for (const e of problem.errors || []) {
      const field = String(e.field).replace(/\[(\d+)\]/g, ".$1");
      const [target, label] = errorTarget(prefix, field);
      if (!target || !form.contains(target)) { rest.push(`${e.field}: ${e.rule}`); continue; }
      target.textContent = (target.textContent ? target.textContent + "; " : "") + label + e.rule;
      const input = form.querySelector(`[data-field="${target.id.slice(prefix.length)}"]`);
      if (input) { input.setAttribute("aria-invalid", "true"); first = first || input; }
      else first = first || target.closest("fieldset")?.querySelector("input, select");
    }
    if (rest.length || !(problem.errors || []).length) {
      $(formErr).textContent = rest.length ? rest.join("; ") : (problem.detail || "The request was refused.");
    }
    (first || $(formErr)).focus();
  }

  // the free-surface grid inputs: [input, key of the request's free_surface]
  const FREE_SURFACE_GRID = [["#f-fs-lpp", "cells_per_lpp"], ["#f-fs-beam", "cells_per_beam"],
    ["#f-fs-trunc", "truncation_lpp"]];

  function showMethodFields() {
    $("#fs-grid").hidden = $("#f-method").value !== "free_surface";
    $("#drift-field").hidden = $("#f-method").value !== "lifting";
  }

  async function submitStudy(ev) {
    ev.preventDefault();
    const form = $("#study-form");
    clearErrors(form);
    const offsets = $("#f-offsets").value.split(/[,;\s]+/).filter((s) => s !== "").map(number);
    const body = {
      vessel: $("#f-vessel").value,
      canal: { width_m: number($("#f-width").value), depth_m: number($("#f-depth").value) },
      offsets_m: offsets,
      mesh: $("#f-mesh").value,
    };
    const ukc = number($("#f-ukc").value);
    if (ukc !== null) body.required_ukc_m = ukc;
    const gm = number($("#f-gm").value);
    if (gm !== null) body.gm_m = gm;
    body.method = $("#f-method").value;
    if (body.method === "free_surface") {
      const grid = {};
      for (const [id, key] of FREE_SURFACE_GRID) {
        const v = number($(id).value);
        if (v !== null) grid[key] = v;
      }
      if (Object.keys(grid).length) body.free_surface = grid;
    }
    if (body.method === "lifting") {
      const drift = number($("#f-drift").value);
      if (drift !== null) body.drift_deg = drift;
    }
    const btn = $("#submit-study");
    btn.disabled = true;
    $("#submit-status").textContent = "Submitting…";
    try {
      const r = await api("/v1/squat-studies", {
        method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
      });
      if (r.status === 202) {
        const job = await r.json();
        $("#submit-status").textContent = "Submitted: study " + job.id.slice(0, 8) + " is " + job.status + ".";
        await refreshList();
      } else {
        $("#submit-status").textContent = "";
        showErrors(form, await problemOf(r));
      }
    } catch (e) {
      $("#submit-status").textContent = "";
      $("#form-err").textContent = "The service does not answer: " + e.message;
    } finally { btn.disabled = false; }
  }

  function numberList(text) {
    return String(text).split(/[,;\s]+/).filter((s) => s !== "").map(number);
  }

  function campaignBody() {
    const seas = $("#c-seas").value.split(/[;\n]+/).map((t) => t.trim()).filter((t) => t !== "").map((t) => {
      const [hs, tz, ...more] = t.split(/[,\s]+/).map(number);
      const s = {};
      if (hs !== undefined) s.hs_m = hs;
      if (tz !== undefined) s.tz_s = tz;
      if (more.length) s.extra = more; // refused by the API, which names the sea state
      return s;
    });
    const body = {
      vessel: $("#c-vessel").value,
      speed_kn: number($("#c-speed").value),
      loadings_kg_m: numberList($("#c-kg").value),
      sea_states: seas,
      headings_deg: numberList($("#c-headings").value),
      realisations_per_cell: number($("#c-real").value),
      duration_s: number($("#c-duration").value),
      seed: number($("#c-seed").value),
      options: {
        dt_s: number($("#c-dt").value), hull_panels: number($("#c-hull-panels").value),
        wetted_panels: number($("#c-wetted-panels").value), hydrodynamics: $("#c-hydro").checked,
      },
      criteria: {},
    };
    const name = $("#c-name").value.trim();
    if (name) body.name = name;
    for (const [key, id] of [["roll_limit_deg", "#c-roll"], ["zr_limit_m", "#c-zr"], ["vm_limit_m3", "#c-vm"],
      ["capsize_probability_limit", "#c-pcap"], ["stability_failure_probability_limit", "#c-pfail"]]) {
      const v = number($(id).value);
      if (v !== null) body.criteria[key] = v;
    }
    for (const k of ["speed_kn", "realisations_per_cell", "duration_s", "seed"]) if (body[k] === null) delete body[k];
    for (const k of Object.keys(body.options)) if (body.options[k] === null) delete body.options[k];
    return body;
  }

  // POST a campaign definition; on a refusal onProblem(problem) says why. Shared by the form and the file.
  async function postCampaign(body, btn, status, onProblem, onError) {
    btn.disabled = true;
    status.textContent = "Submitting…";
    try {
      const r = await api("/v1/seakeeping-campaigns", {
        method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
      });
      if (r.status === 202) {
        const job = await r.json();
        status.textContent = "Submitted: campaign " + job.id.slice(0, 8) + " is " + job.status + ".";
        await refreshList();
      } else {
        status.textContent = "";
        onProblem(await problemOf(r));
      }
    } catch (e) {
      status.textContent = "";
      onError.textContent = "The service does not answer: " + e.message;
    } finally { btn.disabled = false; }
  }

  function submitCampaign(ev) {
    ev.preventDefault();
    const form = $("#campaign-form");
    clearErrors(form);
    return postCampaign(campaignBody(), $("#submit-campaign"), $("#csubmit-status"),
      (p) => showErrors(form, p, "cerr-", "#cform-err"), $("#cform-err"));
  }

  async function submitCampaignFile(ev) {
    ev.preventDefault();
    const err = $("#cerr-file"), input = $("#c-file");
    err.textContent = "";
    input.removeAttribute("aria-invalid");
    const refuse = (text) => { err.textContent = text; input.setAttribute("aria-invalid", "true"); input.focus(); };
    const file = input.files[0];
    if (!file) { refuse("Choose a JSON file first."); return; }
    let body;
    try { body = JSON.parse(await file.text()); } catch (e) { refuse(`${file.name} is not JSON: ${e.message}`); return; }
    // the file's fields are not the form's: every rule is listed here, with its field
    await postCampaign(body, $("#submit-campaign-file"), $("#cfile-status"), (p) => refuse(
      (p.errors || []).length ? p.errors.map((e) => `${e.field}: ${e.rule}`).join("; ") : (p.detail || "refused")), err);
  }

  // A transit definition file, posted as it is: the library's rules, listed with the file's own field names.
  async function submitTransitFile(ev) {
    ev.preventDefault();
    const err = $("#terr-file"), input = $("#t-file"), btn = $("#submit-transit-file"), status = $("#tfile-status");
    err.textContent = "";
    input.removeAttribute("aria-invalid");
    const refuse = (text) => { err.textContent = text; input.setAttribute("aria-invalid", "true"); input.focus(); };
    const file = input.files[0];
    if (!file) { refuse("Choose a JSON file first."); return; }
    let body;
    try { body = JSON.parse(await file.text()); } catch (e) { refuse(`${file.name} is not JSON: ${e.message}`); return; }
    btn.disabled = true;
    status.textContent = "Submitting…";
    try {
      const r = await api("/v1/transit-plans", {
        method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
      });
      if (r.status === 202) {
        const job = await r.json();
        status.textContent = "Submitted: transit plan " + job.id.slice(0, 8) + " is " + job.status + ".";
        await refreshList();
      } else {
        status.textContent = "";
        const p = await problemOf(r);
        refuse((p.errors || []).length ? p.errors.map((e) => `${e.field}: ${e.rule}`).join("; ") : (p.detail || "refused"));
      }
    } catch (e) {
      status.textContent = "";
      err.textContent = "The service does not answer: " + e.message;
    } finally { btn.disabled = false; }
  }

  // ---------------------------------------------------------------- result page
  function route() {
    const m = location.hash.match(/^#(study|campaign|transit)\/([\w-]+)$/);
    if (m && apiKey && m[1] === "study") showStudy(m[2], true);
    else if (m && apiKey && m[1] === "transit") showTransit(m[2], true);
    else if (m && apiKey) showCampaign(m[2], true);
    else showList();
  }

  function forgetFigures() {
    for (const u of blobUrls) URL.revokeObjectURL(u);
    blobUrls.clear();
  }

  function showList() {
    current = null;
    currentCampaign = null;
    currentTransit = null;
    forgetFigures();
    showView("list-view");
  }

  function showView(id) {
    for (const v of ["list-view", "result-view", "campaign-view", "transit-view"]) $("#" + v).hidden = v !== id;
  }

  // GET a job for its page (views "#result" and "#camp": -h, -summary, -body); a refusal is said there
  async function fetchJobPage(path, view, label, focus) {
    const r = await api(path);
    if (r.ok) return r.json();
    $(view + "-h").textContent = label + " not found";
    $(view + "-summary").textContent = (await problemOf(r)).detail;
    $(view + "-body").hidden = true;
    if (focus) $(view + "-h").focus();
    return null;
  }

  function renderSummary(job) {
    const req = job.request || {};
    const c = req.canal || {};
    const canal = c.points_y_z_m ? "a canal section" : `a canal ${c.width_m} m wide and ${c.depth_m} m deep`;
    const ukc = req.required_ukc_m ?? req.required_keel_clearance_m;  // the latter: studies submitted before the rename
    let text = `${req.vessel} in ${canal}, offsets ${(req.offsets_m || []).join(", ")} m` +
      (ukc != null ? `, required keel clearance ${ukc} m` : "") +
      `, ${req.mesh} mesh, ${METHOD_NAMES[req.method || "double_body"] || req.method}` +
      (req.method === "lifting" ? ` at a drift of ${req.drift_deg || 0} deg (+ bow to port)` : "") +
      `. Status: ${job.status}`;
    if (job.status === "running" || job.status === "queued") text += ` (${job.progress.done} of ${job.progress.total} offsets done)`;
    if (job.status === "queued" && job.progress.stage) text += `, waiting: ${job.progress.stage}`;
    if (job.status === "failed") text += `: ${job.error}`;
    text += ".";
    const speeds = job.status === "succeeded" && job.result ?
      job.result.offsets.map((o) => o.allowable_speed_m_s).filter((u) => u !== undefined) : [];
    if (speeds.length) {
      const lo = Math.min(...speeds), hi = Math.max(...speeds);
      const range = (f, d) => lo === hi ? (lo * f).toFixed(d) : `${(lo * f).toFixed(d)} to ${(hi * f).toFixed(d)}`;
      text += ` Allowable speed ${range(1, 2)} m/s (${range(1 / KNOT_M_S, 1)} kn) over these offsets.`;
    }
    const res = job.status === "succeeded" ? job.result : null;
    if (res && res.critical_speed_m_s != null) {
      text += ` Critical (Schijf) speed ${res.critical_speed_m_s.toFixed(2)} m/s, accepted up to ` +
        `${res.speed_limit_m_s.toFixed(2)} m/s.`;
    }
    const iterations = res ? res.offsets.map((o) => o.feedback_iterations).filter((n) => n != null) : [];
    if (iterations.length && res.method === "free_surface") {
      text += ` Sinkage and trim fed back in ${Math.min(...iterations)}` +
        (Math.max(...iterations) > Math.min(...iterations) ? ` to ${Math.max(...iterations)}` : "") + " iterations.";
    }
    $("#result-summary").textContent = text;
  }

  const METHOD_NAMES = { double_body: "double body", free_surface: "free surface", lifting: "lifting (Kutta wake)" };

  async function showStudy(id, focus) {
    currentCampaign = null;
    currentTransit = null;
    showView("result-view");
    const job = await fetchJobPage("/v1/squat-studies/" + encodeURIComponent(id), "#result", "Squat study", focus);
    if (!job) return;
    const first = !current || current.id !== job.id || current.status !== job.status;
    current = job;
    $("#result-h").textContent = `Squat study ${job.id.slice(0, 8)}: ${job.request.vessel}`;
    renderSummary(job);
    if (focus) $("#result-h").focus();
    if (job.status !== "succeeded") { $("#result-body").hidden = true; return; }
    $("#result-body").hidden = false;
    if (first) {
      renderTable(job);
      const speeds = job.result.offsets.map((o) => o.allowable_speed_m_s).filter((u) => u > 0);
      $("#f-speed").value = speeds.length ? Math.min(...speeds).toFixed(2) : "5";
      const freeSurface = job.result.method === "free_surface";
      // the double body's figures scale with U^2 and its Cp: a free-surface result has its elevation instead
      $("#free-surface-figures").hidden = !freeSurface;
      $("#double-body-figures").hidden = freeSurface;
      // the lifting study stores no hull pressure; its values scale with U^2 as the double body's
      $("#pressure-figures").hidden = job.result.method === "lifting";
      for (const id of ["#f-pressure-offset", "#f-fs-offset"]) {
        $(id).replaceChildren(...job.request.offsets_m.map((y) => el("option", { value: String(y), textContent: `${y} m` })));
      }
      for (const fig of document.querySelectorAll("#result-view figure.plot")) {
        if (!fig.closest("[hidden]")) loadPlot(fig);
      }
    }
  }

  function loadPlot(fig, params) {
    return loadFigure(fig, `/v1/squat-studies/${current.id}/plots/${fig.dataset.plot}.svg`, params);
  }

  // Fetch an SVG with the key and show it from a blob: URL; a figure the API cannot give (an error
  // answer, a route not there, an image that does not decode) leaves a placeholder saying why.
  async function loadFigure(fig, path, params) {
    const name = fig.dataset.plot;
    const box = fig.querySelector(".plot-box");
    box.setAttribute("aria-busy", "true");
    box.replaceChildren("Loading the figure…");
    const q = params ? "?" + new URLSearchParams(params) : "";
    const ticket = String(++plotRequests);
    fig.dataset.ticket = ticket; // a slower, older answer must not replace a newer figure
    const missing = (text) => {
      box.replaceChildren(el("p", { className: "plot-missing", textContent: "Figure not available: " + text }));
      box.setAttribute("aria-busy", "false");
    };
    let r;
    try { r = await api(path + q); } catch (e) { if (fig.dataset.ticket === ticket) missing(e.message); return null; }
    if (fig.dataset.ticket !== ticket) return null;
    if (!r.ok) {
      const p = await problemOf(r);
      if (r.status === 422) {
        box.replaceChildren(el("p", { className: "field-error", textContent: p.detail || ("HTTP " + r.status) }));
        box.setAttribute("aria-busy", "false");
      } else missing(r.status === 404 && /^not found$/i.test(p.detail || "") ? "this service does not draw it (yet)"
        : (p.detail || "HTTP " + r.status));
      return p;
    }
    const blob = await r.blob();
    if (fig.dataset.ticket !== ticket) return null;
    const url = URL.createObjectURL(blob);
    blobUrls.add(url);
    const img = el("img", { src: url, alt: fig.querySelector("figcaption").textContent });
    img.dataset.plot = name;
    img.addEventListener("error", () => { if (fig.dataset.ticket === ticket) missing("the image did not load"); });
    box.replaceChildren(img);
    box.setAttribute("aria-busy", "false");
    return null;
  }

  const COLUMNS = [
    ["offset_m", "offset [m]", 1, 1],
    ["sinkage_m", "sinkage amidships [mm]", 1000, 2],
    ["trim_rad", "trim [mrad] (+ by the head)", 1000, 3],
    ["heel_rad", "heel [mrad] (+ starboard)", 1000, 3],
    ["sinkage_max_m", "deepest corner [mm]", 1000, 2],
    ["keel_clearance_m", "keel clearance [m]", 1, 3],
    ["F2_N", "side force F2 [kN]", 0.001, 2],
    ["allowable_speed_m_s", "allowable speed [m/s]", 1, 2],
    ["allowable_speed_m_s", "allowable speed [kn]", 1 / KNOT_M_S, 1],
    ["allowable_speed_limited_by", "limited by", null, 0],
    ["feedback_iterations", "feedback iterations", 1, 0],
    // a lifting study's: the potential part with the Kutta wake, the cross-flow drag apart, their sums
    ["drift_deg", "drift [deg] (+ bow to port)", 1, 1],
    ["Y_prime", "Y' (+ port)", 1, 5],
    ["N_prime", "N' (+ bow to port)", 1, 5],
    ["F2_cross_flow_N", "cross-flow F2 [kN]", 0.001, 2],
    ["F6_cross_flow_Nm", "cross-flow F6 [MN m]", 1e-6, 3],
    ["Y_prime_cross_flow", "cross-flow Y'", 1, 5],
    ["N_prime_cross_flow", "cross-flow N'", 1, 5],
    ["F2_total_N", "total F2 [kN]", 0.001, 2],
    ["F6_total_Nm", "total F6 [MN m]", 1e-6, 3],
    ["Y_prime_total", "total Y'", 1, 5],
    ["N_prime_total", "total N'", 1, 5],
  ];

  function fixed(x, digits) {
    const t = x.toFixed(digits);
    return /^-0\.?0*$/.test(t) ? t.slice(1) : t; // no "-0.000"
  }

  function renderTable(job) {
    const rows = job.result.offsets;
    const fedBack = job.result.method === "free_surface"; // the double body solves once (0 iterations)
    const cols = COLUMNS.filter(([k]) => rows.some((r) => r[k] !== undefined) && (fedBack || k !== "feedback_iterations"));
    const thead = $("#offsets-table thead"), tbody = $("#offsets-table tbody");
    thead.replaceChildren(el("tr", {}, ...cols.map(([, h]) => el("th", { scope: "col", textContent: h }))));
    tbody.replaceChildren(...rows.map((r) => el("tr", {}, ...cols.map(([k, , f, d]) => {
      const v = r[k];
      const text = v === undefined || v === null ? "" : f === null ? String(v).replace(/_/g, " ") : fixed(v * f, d);
      return el("td", { textContent: text, className: f === null ? "text" : "" });
    }))));
    const u = job.result.speed_m_s || 1;
    const how = job.result.method === "free_surface"
      ? "(solved at that speed with the free surface; they do not scale with the square of the speed); " +
        "allowable speed by a search over speed"
      : "(they grow with the square of the speed); allowable speed with the shallow-water factor" +
        (job.result.method === "lifting"
          ? `; at a drift of ${job.result.drift_deg} deg, forces in the ship's axes: F2, Y', N' the potential ` +
            "part with the Kutta wake, the cross-flow drag apart and the totals their sum"
          : "");
    $("#table-note").textContent = `Sinkage, trim, heel, keel clearance and side force at ${u} m/s ${how}, ` +
      `${job.result.n_panels} panels, ${job.result.method_description || job.result.method}.`;
  }

  async function redraw(ev) {
    ev.preventDefault();
    $("#err-speed").textContent = "";
    $("#f-speed").removeAttribute("aria-invalid");
    const u = Number($("#f-speed").value);
    if (!(u > 0)) {
      $("#err-speed").textContent = "Enter a speed greater than 0 m/s.";
      $("#f-speed").setAttribute("aria-invalid", "true");
      $("#f-speed").focus();
      return;
    }
    const gen = ++redraws;
    loadPlot($("#plot-sinkage-speed"), { quantity: $("#f-quantity").value });
    for (const name of ["sinkage-offset", "side-force"]) {
      const p = await loadPlot($("#plot-" + name), { speed_m_s: u });
      if (gen !== redraws) return; // a newer redraw owns the error field
      if (p && p.errors) {
        $("#err-speed").textContent = p.errors.map((e) => e.rule).join("; ");
        $("#f-speed").setAttribute("aria-invalid", "true");
      }
    }
  }

  function download(ext) {
    return downloadFile(`/v1/squat-studies/${current.id}/result.${ext}`, `squat-study-${current.id}.${ext}`);
  }

  async function downloadFile(path, filename) {
    const r = await api(path);
    if (!r.ok) { banner("Download failed: " + (await problemOf(r)).detail); return; }
    const url = URL.createObjectURL(await r.blob());
    const a = el("a", { href: url, download: filename });
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 10000);
  }

  // ---------------------------------------------------------------- campaign page
  const CRITERION = { zr: "relative motion Z_re", roll: "roll phi_e", vm: "water on deck V_m",
    capsize: "capsize probability", stability_failure: "stability-failure probability" };
  const LIMIT_STATUS = { interpolated: "interpolated between grid points", extrapolated: "extrapolated (within one step)",
    bounded_above: "at least (every Hs of the grid passes)", bounded_below: "below the grid (the lowest Hs fails)" };

  function fmt(x, d) { return x === null || x === undefined ? "–" : fixed(Number(x), d); }

  function campaignPath(suffix) { return `/v1/seakeeping-campaigns/${currentCampaign.id}${suffix}`; }

  function renderCampaignHead(job) {
    const req = job.request || {};
    const seas = [];
    for (const t of req.tables || []) for (const s of t.sea_states || []) seas.push(`(${s.hs_m}, ${s.tz_s})`);
    const kgs = [...new Set((req.tables || []).flatMap((t) => t.loadings_kg_m || []))];
    const o = req.options || {};
    let text = `${req.vessel} at ${req.speed_kn} kn, KG ${kgs.join(", ")} m, sea states (Hs m, Tz s) ` +
      `${[...new Set(seas)].join(" ")}, headings ${(req.headings_deg || []).join(", ")} deg: ${nCells(req)} cells x ` +
      `${req.realisations_per_cell} realisation(s) of ${req.duration_s} s (dt ${o.dt_s} s, ${o.hull_panels} panels` +
      `${o.hydrodynamics === false ? ", no radiation or diffraction" : ""}). Status: ${job.status}`;
    if (job.status === "failed" && job.error) text += `: ${job.error}`;
    $("#camp-summary").textContent = text + ".";
    const done = job.progress.done, total = job.progress.total || 1;
    const bar = $("#camp-progress");
    bar.max = total;
    bar.value = done;
    const pct = Math.round(100 * done / total);
    const said = `${done} of ${job.progress.total} realisations done (${pct} %)` +
      (job.status === "queued" ? ", waiting for a worker" + (job.progress.stage === "warming up" ? " (warming up)" : "") :
        job.status === "running" ? ", running" : "");
    const live = $("#camp-progress-text"); // a live region: rewritten only when it changes
    if (live.textContent !== said) live.textContent = said;
    $("#camp-cancel").hidden = TERMINAL.includes(job.status);
  }

  async function showCampaign(id, focus) {
    current = null;
    currentTransit = null;
    showView("campaign-view");
    const job = await fetchJobPage("/v1/seakeeping-campaigns/" + encodeURIComponent(id), "#camp", "Seakeeping campaign",
      focus);
    if (!job) { currentCampaign = null; return; }
    const first = !currentCampaign || currentCampaign.id !== job.id || currentCampaign.status !== job.status;
    currentCampaign = job;
    $("#camp-h").textContent = `Seakeeping campaign ${job.id.slice(0, 8)}` + (job.request.name ? `: ${job.request.name}` : "");
    renderCampaignHead(job);
    if (focus) $("#camp-h").focus();
    if (job.status !== "succeeded") { $("#camp-body").hidden = true; return; }
    $("#camp-body").hidden = false;
    if (!first) return;
    const result = job.result || {};
    renderLimits(result.limits || {});
    renderPolar((result.limits || {}).polar || []);
    const cells = await loadCells(job.id);
    renderMatrices(result.matrices || [], cells);
    loadCampaignFigures();
  }

  function renderLimits(lim) {
    const rows = lim.limits || [];
    const head = ["KG [m]", "Tz [s]", "heading [deg]", "Hs limit [m]", "how found", "limiting criterion", "Hs of the grid [m]"];
    $("#limits-table thead").replaceChildren(el("tr", {}, ...head.map((h, i) =>
      el("th", { scope: "col", textContent: h, className: i > 3 ? "text" : "" }))));
    $("#limits-table tbody").replaceChildren(...rows.map((x) => {
      const tr = el("tr", {},
        el("td", { textContent: fmt(x.kg_m, 2) }), el("td", { textContent: fmt(x.tz_s, 1) }),
        el("td", { textContent: fmt(x.heading_deg, 0) }),
        el("td", { textContent: x.hs_limit_m === null || x.hs_limit_m === undefined ? "none" : fmt(x.hs_limit_m, 2) }),
        el("td", { className: "text", textContent: LIMIT_STATUS[x.status] || x.status || "" }),
        el("td", { className: "text", textContent: CRITERION[x.limiting_criterion] || x.limiting_criterion || "–" }),
        el("td", { className: "text", textContent: (x.hs_grid_m || []).join(", ") }));
      tr.dataset.status = x.status || "";
      return tr;
    }));
    const missing = (lim.missing_cells || []).length;
    $("#limits-note").textContent = rows.length ? "Per loading, Tz and heading, the largest significant wave height at " +
      "which every criterion is met (linear in each criterion's ratio to its limit between grid points)." +
      (missing ? ` ${missing} cell(s) have no result and are left out.` : "") : "No limit lines.";
  }

  const cellKey = (kg, hs, tz, h) => [kg, hs, tz, h].map((x) => Number(x).toFixed(6)).join("|");

  function showCell(index) {
    $("#c-cell").value = String(index);
    loadCellFigures();
    const h = $("#cell-h");
    h.scrollIntoView();
    h.focus();
  }

  // One table per (table, KG); each cell run is a button showing that cell's figures below.
  function renderMatrices(matrices, cells) {
    const index = new Map(cells.map((c) => [cellKey(c.kg_m, c.hs_m, c.tz_s, c.heading_deg), c.index]));
    const box = $("#matrices");
    box.replaceChildren();
    matrices.forEach((m, k) => {
      const t = el("table", { className: "data matrix" });
      t.id = "matrix-" + k;
      const name = m.table && m.table.includes(`KG ${m.kg_m}`) ? m.table : `${m.table || "Table"} (KG ${m.kg_m} m)`;
      t.append(el("caption", { textContent: name + ": Z_re [m] / phi_e [deg] / V_m [m³]" }));
      t.append(el("thead", {}, el("tr", {}, el("th", { scope: "col", textContent: "heading [deg]" }),
        ...m.columns.map((c) => el("th", { scope: "col", textContent: `Hs ${c.hs_m} m, Tz ${c.tz_s} s` })))));
      const tbody = el("tbody");
      m.rows_heading_deg.forEach((h, i) => {
        tbody.append(el("tr", {}, el("th", { scope: "row", textContent: String(h) }), ...m.cells[i].map((c, j) => {
          const cls = c.capsized ? "cap" : c.passed === false ? "fail" : c.passed ? "pass" : "";
          const k = index.get(cellKey(m.kg_m, m.columns[j].hs_m, m.columns[j].tz_s, h));
          const td = el("td", { className: cls });
          const inner = c.text && k !== undefined ? el("button", { type: "button", className: "cell-link", textContent: c.text })
            : el("span", { textContent: c.text || "not run" });
          if (inner.tagName === "BUTTON") {
            inner.title = `Figures of cell #${k}`;
            inner.addEventListener("click", () => showCell(k));
            td.dataset.cell = String(k);
          }
          td.append(inner);
          if (cls === "fail") inner.append(el("span", { className: "visually-hidden", textContent: " (fails a criterion)" }));
          if (cls === "cap") inner.append(el("span", { className: "visually-hidden", textContent: " (capsized)" }));
          return td;
        })));
      });
      t.append(tbody);
      box.append(el("div", { className: "table-scroll" }, t));
    });
    if (!matrices.length) box.append(el("p", { className: "help", textContent: "No matrices in this result." }));
  }

  function renderPolar(polar) {
    $("#polar-table thead").replaceChildren(el("tr", {}, ...["KG [m]", "Hs [m]", "Tz [s]", "safe headings [deg]",
      "unsafe headings [deg] (criterion)"].map((h) => el("th", { scope: "col", textContent: h }))));
    $("#polar-table tbody").replaceChildren(...polar.map((p) => el("tr", {},
      el("td", { textContent: String(p.kg_m) }), el("td", { textContent: String(p.hs_m) }),
      el("td", { textContent: String(p.tz_s) }),
      el("td", { textContent: (p.safe_headings_deg || []).join(", ") || "none" }),
      el("td", { textContent: (p.unsafe_headings || []).map((u) =>
        `${u.heading_deg} (${CRITERION[u.criterion] || u.criterion || "?"})`).join(", ") || "none" }))));
  }

  async function loadCells(id) {
    const sel = $("#c-cell");
    sel.replaceChildren();
    const cells = [];
    let token = null;
    do {
      const q = new URLSearchParams({ page_size: "100" });
      if (token) q.set("page_token", token);
      const r = await api(`/v1/seakeeping-campaigns/${id}/cells?${q}`);
      if (!r.ok) return cells;
      const page = await r.json();
      cells.push(...page.items);
      for (const c of page.items) {
        const verdict = c.capsized ? ", capsized" : c.passed === false ? ", fails" : "";
        sel.append(el("option", { value: String(c.index),
          textContent: `#${c.index}: KG ${c.kg_m} m, Hs ${c.hs_m} m, Tz ${c.tz_s} s, heading ${c.heading_deg} deg${verdict}` }));
      }
      token = page.next_page_token;
    } while (token && (!currentCampaign || currentCampaign.id === id));
    return cells;
  }

  function loadCampaignFigures() {
    loadFigure($("#cplot-table1"), campaignPath("/plots/table1.svg"), { quantity: $("#c-quantity").value });
    loadFigure($("#cplot-polar"), campaignPath("/plots/polar.svg"));
    loadCellFigures();
  }

  function loadCellFigures() {
    const i = $("#c-cell").value;
    for (const name of ["time-history", "weibull"]) {
      const fig = $("#cplot-" + name);
      if (i === "") { fig.querySelector(".plot-box").replaceChildren("No cell."); continue; }
      loadFigure(fig, campaignPath(`/cells/${encodeURIComponent(i)}/plots/${name}.svg`));
    }
  }

  async function cancelCampaign() {
    const r = await api(`/v1/jobs/${currentCampaign.id}/cancel`, { method: "POST" });
    if (!r.ok) { banner("Cancel failed: " + (await problemOf(r)).detail); return; }
    await showCampaign(currentCampaign.id);
  }

  // ---------------------------------------------------------------- transit-plan page
  function transitPath(suffix) { return `/v1/transit-plans/${currentTransit.id}${suffix}`; }

  function renderTransitHead(job) {
    const req = job.request || {};
    const legs = req.route || [], dep = req.departures || {}, crit = req.criterion || {};
    let text = `${req.vessel} at draughts ${req.draught_fore_m} m fore, ${req.draught_aft_m} m aft, ` +
      `${legs.length} leg(s) (${legs.map((l) => l.name || "").join(", ")}), departures ${fmtTime(dep.start_utc)} to ` +
      `${fmtTime(dep.end_utc)} every ${dep.step_s} s; criterion p_touch <= ${crit.max_p_touch}` +
      `, net clearance >= ${crit.min_net_ukc_m ?? 0} m. Status: ${job.status}`;
    if (job.status === "failed" && job.error) text += `: ${job.error}`;
    $("#transit-summary").textContent = text + ".";
    const done = job.progress.done, total = job.progress.total || 1;
    const bar = $("#transit-progress");
    bar.max = total;
    bar.value = done;
    const said = `${done} of ${job.progress.total} legs solved` +
      (job.status === "queued" ? ", waiting for a worker" + (job.progress.stage === "warming up" ? " (warming up)" : "") :
        job.status === "running" ? ", running" : "");
    const live = $("#transit-progress-text"); // a live region: rewritten only when it changes
    if (live.textContent !== said) live.textContent = said;
    $("#transit-cancel").hidden = TERMINAL.includes(job.status);
  }

  function renderTransitBody(job) {
    const res = job.result || {};
    const md = res.max_draught;
    let verdict = `${res.n_go} of ${res.n_departures} departures go, in ${(res.windows || []).length} tidal window(s).`;
    if (md && md.max_draught_fore_m != null) {
      verdict += ` Maximum draught at ${fmtTime(md.departure_utc)}: ${fmt(md.max_draught_fore_m, 3)} m fore, ` +
        `${fmt(md.max_draught_aft_m, 3)} m aft (${md.hydrodynamics}).`;
    } else if (md && md.settled === false) {
      verdict += ` The maximum draught at ${fmtTime(md.departure_utc)} did not settle in ${md.resolves} re-solves.`;
    } else if (md) verdict += ` At ${fmtTime(md.departure_utc)} no draught passes.`;
    $("#transit-verdict").textContent = verdict;
    $("#windows-table thead").replaceChildren(el("tr", {}, ...["opens (UTC)", "closes (UTC)", "length [h]"].map((h) =>
      el("th", { scope: "col", textContent: h }))));
    $("#windows-table tbody").replaceChildren(...(res.windows || []).map((w) => el("tr", {},
      el("td", { textContent: fmtTime(w.open_utc) }), el("td", { textContent: fmtTime(w.close_utc) }),
      el("td", { textContent: fmt((Date.parse(w.close_utc) - Date.parse(w.open_utc)) / 3.6e6, 2) }))));
    const head = ["leg", "length [km]", "speed [m/s]", "charted depth [m]", "allowance [m]", "lowest net clearance [m]",
      "highest net clearance [m]", "deepest-point squat [m]", "largest keel motion sigma [m]"];
    $("#legs-table thead").replaceChildren(el("tr", {}, ...head.map((h, i) =>
      el("th", { scope: "col", textContent: h, className: i === 0 ? "text" : "" }))));
    $("#legs-table tbody").replaceChildren(...(res.legs || []).map((l) => {
      const sinks = ((l.squat || {}).results || []).filter((r) => r.sinkage_max_m != null).map((r) => r.sinkage_max_m);
      const sig = l.wave_response ? Math.max(...Object.values(l.wave_response.sigma_m).flat()) : null;
      const range = sinks.length ? (Math.min(...sinks) === Math.max(...sinks) ? fmt(sinks[0], 3)
        : `${fmt(Math.min(...sinks), 3)} to ${fmt(Math.max(...sinks), 3)}`) : "–";
      return el("tr", {}, el("td", { className: "text", textContent: l.name }),
        el("td", { textContent: fmt(l.length_m / 1000, 2) }), el("td", { textContent: fmt(l.speed_m_s, 2) }),
        el("td", { textContent: fmt(l.charted_depth_m, 2) }), el("td", { textContent: fmt(l.allowance_m, 2) }),
        el("td", { textContent: fmt(l.window_min_net_ukc_m, 3) }), el("td", { textContent: fmt(l.window_max_net_ukc_m, 3) }),
        el("td", { textContent: range }), el("td", { textContent: sig === null ? "no waves" : fmt(sig, 3) }));
    }));
    $("#legs-note").textContent = "Net clearance: the leg's lowest static net under-keel clearance for a departure, " +
      "lowest and highest over the window. Squat: the deepest keel point's sinkage over the solved tide levels. " +
      "Sigma: the standard deviation of the wave-induced vertical motion of the keel points (largest of them).";
  }

  async function showTransit(id, focus) {
    current = null;
    currentCampaign = null;
    showView("transit-view");
    const job = await fetchJobPage("/v1/transit-plans/" + encodeURIComponent(id), "#transit", "Transit plan", focus);
    if (!job) { currentTransit = null; return; }
    const first = !currentTransit || currentTransit.id !== job.id || currentTransit.status !== job.status;
    currentTransit = job;
    $("#transit-h").textContent = `Transit plan ${job.id.slice(0, 8)}` + (job.request.name ? `: ${job.request.name}` : "");
    renderTransitHead(job);
    if (focus) $("#transit-h").focus();
    if (job.status !== "succeeded") { $("#transit-body").hidden = true; return; }
    $("#transit-body").hidden = false;
    if (!first) return;
    renderTransitBody(job);
    for (const fig of document.querySelectorAll("#transit-view figure.plot")) {
      loadFigure(fig, transitPath(`/plots/${fig.dataset.plot}.svg`));
    }
  }

  async function cancelTransit() {
    const r = await api(`/v1/jobs/${currentTransit.id}/cancel`, { method: "POST" });
    if (!r.ok) { banner("Cancel failed: " + (await problemOf(r)).detail); return; }
    await showTransit(currentTransit.id);
  }

  // ---------------------------------------------------------------- wiring
  document.addEventListener("DOMContentLoaded", () => {
    $("#signin-form").addEventListener("submit", (ev) => { ev.preventDefault(); signIn($("#apikey").value); });
    $("#signout").addEventListener("click", signOut);
    $("#study-form").addEventListener("submit", submitStudy);
    $("#f-method").addEventListener("change", showMethodFields);
    showMethodFields();
    $("#free-surface-form").addEventListener("submit", (ev) => {
      ev.preventDefault();
      loadPlot($("#plot-free-surface"), { offset_m: $("#f-fs-offset").value });
    });
    $("#speed-form").addEventListener("submit", redraw);
    $("#back").addEventListener("click", () => { location.hash = ""; });
    $("#dl-csv").addEventListener("click", () => download("csv"));
    $("#dl-json").addEventListener("click", () => download("json"));
    $("#pressure-form").addEventListener("submit", (ev) => {
      ev.preventDefault();
      loadPlot($("#plot-pressure"), { offset_m: $("#f-pressure-offset").value });
    });
    $("#campaign-form").addEventListener("submit", submitCampaign);
    $("#campaign-file-form").addEventListener("submit", submitCampaignFile);
    $("#cback").addEventListener("click", () => { location.hash = ""; });
    $("#camp-cancel").addEventListener("click", cancelCampaign);
    $("#table1-form").addEventListener("submit", (ev) => {
      ev.preventDefault();
      loadFigure($("#cplot-table1"), campaignPath("/plots/table1.svg"), { quantity: $("#c-quantity").value });
    });
    $("#cell-form").addEventListener("submit", (ev) => { ev.preventDefault(); loadCellFigures(); });
    const stem = () => `seakeeping-campaign-${currentCampaign.id}`;
    $("#dl-cells-csv").addEventListener("click", () => downloadFile(campaignPath("/cells.csv"), stem() + "-cells.csv"));
    $("#dl-limits-csv").addEventListener("click", () => downloadFile(campaignPath("/limits.csv"), stem() + "-limits.csv"));
    $("#dl-camp-json").addEventListener("click", () => downloadFile(campaignPath("/result.json"), stem() + ".json"));
    $("#transit-file-form").addEventListener("submit", submitTransitFile);
    $("#tback").addEventListener("click", () => { location.hash = ""; });
    $("#transit-cancel").addEventListener("click", cancelTransit);
    const tstem = () => `transit-plan-${currentTransit.id}`;
    for (const name of ["departures", "windows", "legs"]) {
      $(`#dl-${name}-csv`).addEventListener("click", () =>
        downloadFile(transitPath(`/${name}.csv`), `${tstem()}-${name}.csv`));
    }
    $("#dl-transit-json").addEventListener("click", () => downloadFile(transitPath("/result.json"), tstem() + ".json"));
    window.addEventListener("hashchange", () => {
      route();
      if (!location.hash) { const h = $("#studies-h"); h.setAttribute("tabindex", "-1"); h.focus(); }
    });
    if (apiKey) signIn(apiKey); else $("#apikey").focus();
  });
})();
