// Sortable tables: each header of a table.sortable's head (its last row; a header with
// data-sort="none" excepted) becomes a button that sorts the rows of the table's body by that
// column, ascending first, then descending, and marks the header with aria-sort. A cell sorts by
// its data-value when it has one, else by its text; numbers sort as numbers ("1,234.5", "40%")
// and before words; blanks (empty, an em dash) come last in either direction; equal cells keep
// their order. The body's cells line up with the headers (no colspan in sorted rows).
// window.evstudySortable.refresh(table) sorts again after a script changed the cells.
(function () {
  "use strict";
  var BLANKS = ["", "\u2014", "-"];

  function sortKey(cell) {
    if (!cell) { return null; }
    var text = (cell.hasAttribute("data-value") ? cell.getAttribute("data-value") : cell.textContent).trim();
    if (BLANKS.indexOf(text) >= 0) { return null; }
    var value = Number(text.replace(/[,\s%]/g, ""));
    return isNaN(value) ? text : value;
  }

  function compare(a, b) {
    if (typeof a === "number" && typeof b === "number") { return a - b; }
    if (typeof a === "number") { return -1; }
    if (typeof b === "number") { return 1; }
    return a.localeCompare(b, undefined, { numeric: true, sensitivity: "base" });
  }

  function sortRows(table, column, direction) {
    var body = table.tBodies[0];
    if (!body) { return; }
    var rows = Array.prototype.map.call(body.rows, function (row, index) {
      return { row: row, key: sortKey(row.cells[column]), index: index };
    });
    rows.sort(function (a, b) {
      if (a.key === null || b.key === null) {
        return (a.key === null) - (b.key === null) || a.index - b.index;
      }
      return direction * compare(a.key, b.key) || a.index - b.index;
    });
    rows.forEach(function (entry) { body.appendChild(entry.row); });
  }

  function headersOf(table) {
    var head = table.tHead;
    return head && head.rows.length ? head.rows[head.rows.length - 1].cells : [];
  }

  function setUp(table) {
    Array.prototype.forEach.call(headersOf(table), function (header) {
      if (header.getAttribute("data-sort") === "none") { return; }
      var button = document.createElement("button");
      button.type = "button";
      button.className = "sort";
      while (header.firstChild) { button.appendChild(header.firstChild); }
      header.appendChild(button);
      button.addEventListener("click", function () {
        var direction = header.getAttribute("aria-sort") === "ascending" ? -1 : 1;
        Array.prototype.forEach.call(headersOf(table), function (other) { other.removeAttribute("aria-sort"); });
        header.setAttribute("aria-sort", direction === 1 ? "ascending" : "descending");
        sortRows(table, header.cellIndex, direction);
      });
    });
  }

  function refresh(table) {
    var sorted = Array.prototype.filter.call(headersOf(table), function (header) {
      return header.hasAttribute("aria-sort");
    })[0];
    if (sorted) {
      sortRows(table, sorted.cellIndex, sorted.getAttribute("aria-sort") === "descending" ? -1 : 1);
    }
  }

  function start() {
    Array.prototype.forEach.call(document.querySelectorAll("table.sortable"), setUp);
  }

  window.evstudySortable = { refresh: refresh };
  if (document.readyState === "loading") {
    document.addEventListener("DOMContentLoaded", start);
  } else {
    start();
  }
})();
