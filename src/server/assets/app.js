// oscillate's page script: live readings, results updated in place, copy,
// sort and download. No dependencies. Every HTML string inserted here comes
// from this server's own renderers, which escape what the user typed; the
// page's Content-Security-Policy runs no inline script in any case.
"use strict";

function debounce(fn, ms) {
  let timer = 0;
  return (...args) => {
    clearTimeout(timer);
    timer = setTimeout(() => fn(...args), ms);
  };
}

// The query of a form: non-empty fields only, in document order, as a GET
// of the form itself would send them (so the URL reproduces the result).
function formQuery(form) {
  const params = new URLSearchParams();
  for (const [key, value] of new FormData(form)) {
    if (typeof value === "string" && value.trim() !== "") params.append(key, value);
  }
  return params.toString();
}

async function fetchText(url, options) {
  const response = await fetch(url, options);
  return response.text();
}

// Live reading: each input with data-read shows how it is read, debounced,
// and is marked invalid (with the caret below it) while it does not parse.
function liveReading(input) {
  const slot = document.getElementById(input.id + "-reading");
  if (!slot) return;
  let sequence = 0;
  const update = async () => {
    const mine = ++sequence;
    const query = new URLSearchParams({ mode: input.dataset.read, text: input.value });
    const html = await fetchText("/fragment/reading?" + query).catch(() => "");
    if (mine !== sequence) return; // a later keystroke has its own reading
    slot.innerHTML = html;
    const error = slot.querySelector(".diag.err");
    if (error) input.setAttribute("aria-invalid", "true");
    else input.removeAttribute("aria-invalid");
  };
  input.addEventListener("input", debounce(update, 250));
  if (input.value.trim() !== "") update();
}

// Forms with data-fragment update their result section in place and keep
// the state in the URL; without script they submit as ordinary GETs.
function fragmentForm(form) {
  const result = document.getElementById(form.dataset.result);
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    const query = formQuery(form);
    result.setAttribute("aria-busy", "true");
    const html = await fetchText(form.dataset.fragment + "?" + query).catch(
      () => '<div class="error" role="alert"><p>The server could not be reached.</p></div>');
    result.innerHTML = html;
    result.removeAttribute("aria-busy");
    history.replaceState(null, "", form.getAttribute("action") + "?" + query);
    result.setAttribute("tabindex", "-1");
    result.focus();
  });
}

// A changed exercise or part reloads the practice page for it (the part's
// prompt and statement come from the server).
function reloadOnChange(select) {
  select.addEventListener("change", () => {
    const form = select.form;
    const params = new URLSearchParams();
    params.set("exercise", form.elements.exercise.value);
    if (select.name === "part") params.set("part", form.elements.part.value);
    location.assign(form.getAttribute("action") + "?" + params);
  });
}

function announce(button, text) {
  const before = button.textContent;
  button.textContent = text;
  setTimeout(() => { button.textContent = before; }, 1500);
}

async function copy(button) {
  const area = document.getElementById(button.dataset.copy);
  if (!area) return;
  try {
    await navigator.clipboard.writeText(area.value);
  } catch (_) {
    area.select();
    document.execCommand("copy");
  }
  announce(button, "Copied");
}

function sortBy(button) {
  const th = button.closest("th");
  const table = th.closest("table");
  const column = Number(button.dataset.sort);
  const numeric = button.hasAttribute("data-numeric");
  const ascending = th.getAttribute("aria-sort") !== "ascending";
  for (const other of table.querySelectorAll("th")) other.setAttribute("aria-sort", "none");
  th.setAttribute("aria-sort", ascending ? "ascending" : "descending");
  const body = table.tBodies[0];
  const key = (row) => row.cells[column].textContent;
  const rows = Array.from(body.rows);
  rows.sort((a, b) => {
    const order = numeric ? Number(key(a)) - Number(key(b))
                          : key(a).localeCompare(key(b), undefined, { numeric: true });
    return ascending ? order : -order;
  });
  body.append(...rows);
}

// Grading: the files are read here and sent as JSON; the request is kept
// so that the downloads ask for the same report in another format.
let gradeRequest = null;

async function grade(form, event) {
  event.preventDefault();
  const result = document.getElementById("result");
  const submissions = document.getElementById("submissions-file").files[0];
  if (!submissions) return;
  const exercises = [];
  for (const file of document.getElementById("exercise-files").files) {
    exercises.push({ name: file.name, text: await file.text() });
  }
  gradeRequest = { exercises, submissions: { name: submissions.name, text: await submissions.text() } };
  result.setAttribute("aria-busy", "true");
  result.innerHTML = await fetchText("/fragment/grade", {
    method: "POST",
    headers: { "content-type": "application/json" },
    body: JSON.stringify(gradeRequest),
  }).catch(() => '<div class="error" role="alert"><p>The server could not be reached.</p></div>');
  result.removeAttribute("aria-busy");
  result.setAttribute("tabindex", "-1");
  result.focus();
}

async function download(button) {
  if (!gradeRequest) return;
  const format = button.dataset.download;
  const response = await fetch("/api/grade", {
    method: "POST",
    headers: { "content-type": "application/json" },
    body: JSON.stringify({ ...gradeRequest, format }),
  });
  const blob = await response.blob();
  const link = document.createElement("a");
  link.href = URL.createObjectURL(blob);
  link.download = (format === "gradebook" ? "gradebook." : "report.") + (format === "json" ? "json" : "csv");
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(link.href), 10000);
}

document.addEventListener("DOMContentLoaded", () => {
  document.querySelectorAll("input[data-read]").forEach(liveReading);
  document.querySelectorAll("form[data-fragment]").forEach(fragmentForm);
  document.querySelectorAll("select[data-reload]").forEach(reloadOnChange);
  const gradeForm = document.querySelector("form[data-grade]");
  if (gradeForm) gradeForm.addEventListener("submit", (e) => grade(gradeForm, e));
  // Buttons inside results arrive later: one listener for all of them.
  document.addEventListener("click", (event) => {
    const button = event.target.closest("button");
    if (!button) return;
    if (button.dataset.copy) copy(button);
    else if (button.dataset.sort !== undefined) sortBy(button);
    else if (button.dataset.download) download(button);
  });
});
