// Live progress of a study: polls the study's API resource about once a second and updates the
// study's bar, wall time and counts and every run's row (status, bar, headline figures, wall time
// and error) without reloading, until the study finishes. A sorted runs table (sortable.js) is
// sorted again as its cells change.
(function () {
  "use strict";
  var FINISHED = ["succeeded", "failed"];
  var root = document.getElementById("study");
  if (!root) { return; }
  var url = root.getAttribute("data-api");
  var labelsNode = document.getElementById("status-labels");
  var labels = labelsNode ? JSON.parse(labelsNode.textContent) : {};

  function label(status) { return labels[status] || status; }

  // A number as the page writes it (tradestudy.formatting.number with fixed decimals): grouped
  // by thousands, no negative zero, an em dash for none.
  function numberText(value, decimals) {
    if (value === null || value === undefined || !isFinite(value)) { return "\u2014"; }
    var text = Number(value).toLocaleString("en-US", { minimumFractionDigits: decimals, maximumFractionDigits: decimals });
    return /[1-9]/.test(text) ? text : text.replace("-", "");
  }

  function setNumber(cell, value) {
    if (!cell) { return; }
    var none = value === null || value === undefined;
    cell.setAttribute("data-value", none ? "" : String(value));
    cell.textContent = numberText(value, Number(cell.getAttribute("data-decimals") || 0));
  }

  function setBar(bar, status, progress) {
    bar.className = bar.className.replace(/\b(queued|running|succeeded|failed)\b/g, "").trim() + " " + status;
    bar.querySelector("span").style.width = progress + "%";
    bar.setAttribute("aria-valuenow", progress);
  }

  function setBadge(badge, kind, status) {
    badge.textContent = label(status);
    badge.className = "badge " + kind + " " + status;
  }

  function updateRun(run) {
    var row = document.getElementById("run-" + run.id);
    if (!row) { return; }
    row.setAttribute("data-status", run.status);
    setBar(row.querySelector(".bar"), run.status, run.progress);
    setBadge(row.querySelector(".run-status"), "run-status", run.status);
    row.querySelector(".run-progress").textContent = run.progress + "%";
    row.querySelector(".run-error").textContent = run.error || "";
    var figures = run.headline_figures || {};
    Array.prototype.forEach.call(row.querySelectorAll("td[data-figure]"), function (cell) {
      var key = cell.getAttribute("data-figure");
      if (Object.prototype.hasOwnProperty.call(figures, key)) { setNumber(cell, figures[key]); }
    });
    setNumber(row.querySelector(".run-wall-time"), run.wall_time_s);
  }

  function update(body) {
    root.setAttribute("data-status", body.status);
    setBar(root.querySelector(".study-bar"), body.status, body.progress);
    root.querySelector(".study-progress").textContent = body.progress + "%";
    setBadge(root.querySelector(".study-status"), "study-status", body.status);
    var wall = root.querySelector(".study-wall-time-value");
    if (wall) { wall.textContent = numberText(body.wall_time_s, Number(wall.getAttribute("data-decimals") || 0)); }
    Object.keys(body.runs_by_status || {}).forEach(function (status) {
      var cell = root.querySelector('[data-count="' + status + '"]');
      if (cell) { cell.textContent = body.runs_by_status[status]; }
    });
    (body.runs || []).forEach(updateRun);
    var table = root.querySelector("table.runs");
    if (table && window.evstudySortable) { window.evstudySortable.refresh(table); }
    return FINISHED.indexOf(body.status) >= 0;
  }

  function poll() {
    fetch(url, { credentials: "same-origin", headers: { Accept: "application/json" } })
      .then(function (response) { return response.json(); })
      .then(function (body) {
        if (!update(body)) { window.setTimeout(poll, 1000); }
      })
      .catch(function () { window.setTimeout(poll, 2000); });
  }

  if (FINISHED.indexOf(root.getAttribute("data-status")) < 0) { poll(); }
})();
