// Live progress of a study: polls the study's API resource about once a second and updates the
// study's bar and every run's row (status and bar) without reloading, until the study finishes.
(function () {
  "use strict";
  var FINISHED = ["succeeded", "failed"];
  var root = document.getElementById("study");
  if (!root) { return; }
  var url = root.getAttribute("data-api");

  function setBar(bar, status, progress) {
    bar.className = bar.className.replace(/\b(queued|running|succeeded|failed)\b/g, "").trim() + " " + status;
    bar.querySelector("span").style.width = progress + "%";
    bar.setAttribute("aria-valuenow", progress);
  }

  function update(body) {
    root.setAttribute("data-status", body.status);
    setBar(root.querySelector(".study-bar"), body.status, body.progress);
    root.querySelector(".study-progress").textContent = body.progress + "%";
    root.querySelector(".study-status").textContent = body.status;
    root.querySelector(".study-status").className = "badge study-status " + body.status;
    Object.keys(body.runs_by_status || {}).forEach(function (status) {
      var cell = root.querySelector('[data-count="' + status + '"]');
      if (cell) { cell.textContent = body.runs_by_status[status]; }
    });
    (body.runs || []).forEach(function (run) {
      var row = document.getElementById("run-" + run.id);
      if (!row) { return; }
      row.setAttribute("data-status", run.status);
      setBar(row.querySelector(".bar"), run.status, run.progress);
      var badge = row.querySelector(".run-status");
      badge.textContent = run.status;
      badge.className = "badge run-status " + run.status;
      row.querySelector(".run-progress").textContent = run.progress + "%";
      row.querySelector(".run-error").textContent = run.error || "";
    });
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
