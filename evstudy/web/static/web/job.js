// Live progress of a job (a validation, a calibration or a sweep): polls the job's API resource
// about once a second and moves its status badge and bar; when the job finishes the page is
// loaded again, now with the job's results and charts. The badge says the status's label, from
// the page's <script id="status-labels" type="application/json"> when it has one.
(function () {
  "use strict";
  var FINISHED = ["succeeded", "failed"];
  var root = document.getElementById("job");
  if (!root) { return; }
  var url = root.getAttribute("data-api");
  var labelsNode = document.getElementById("status-labels");
  var labels = labelsNode ? JSON.parse(labelsNode.textContent) : {};

  function label(status) { return labels[status] || status.charAt(0).toUpperCase() + status.slice(1); }

  function update(body) {
    var bar = root.querySelector(".job-bar");
    bar.className = bar.className.replace(/\b(queued|running|succeeded|failed)\b/g, "").trim() + " " + body.status;
    bar.querySelector("span").style.width = body.progress + "%";
    bar.setAttribute("aria-valuenow", body.progress);
    root.querySelector(".job-progress").textContent = body.progress + "%";
    var badge = root.querySelector(".job-status");
    badge.textContent = label(body.status);
    badge.className = "badge job-status " + body.status;
    Object.keys(body.runs_by_status || {}).forEach(function (status) {
      var cell = root.querySelector('[data-count="' + status + '"]');
      if (cell) { cell.textContent = body.runs_by_status[status]; }
    });
    return FINISHED.indexOf(body.status) >= 0;
  }

  function poll() {
    fetch(url, { credentials: "same-origin", headers: { Accept: "application/json" } })
      .then(function (response) { return response.json(); })
      .then(function (body) {
        if (update(body)) {
          window.location.reload();
        } else {
          window.setTimeout(poll, 1000);
        }
      })
      .catch(function () { window.setTimeout(poll, 2000); });
  }

  if (root.getAttribute("data-poll") === "true" && FINISHED.indexOf(root.getAttribute("data-status")) < 0) { poll(); }
})();
