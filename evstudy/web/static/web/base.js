// What every page does (base.html loads it in <head>, so the menu is collapsed from the first
// frame): the menu button of narrow screens opens and closes the navigation, and each table
// gets a scroll box of its own, so a wide table scrolls sideways inside it, never the page.
(function () {
  "use strict";
  // app.css collapses the navigation only where this script runs (html.js).
  document.documentElement.classList.add("js");

  function setOpen(button, open) {
    button.setAttribute("aria-expanded", open ? "true" : "false");
  }

  document.addEventListener("click", function (event) {
    var button = event.target.closest(".menu-toggle");
    if (button) { setOpen(button, button.getAttribute("aria-expanded") !== "true"); }
  });

  // Escape closes an open menu and gives the focus back to its button.
  document.addEventListener("keydown", function (event) {
    var button = document.querySelector(".menu-toggle[aria-expanded=true]");
    if (event.key === "Escape" && button) {
      setOpen(button, false);
      button.focus();
    }
  });

  // A box that scrolls takes the keyboard focus, so the arrow keys scroll it too.
  function focusScrolling() {
    document.querySelectorAll(".scroll").forEach(function (box) {
      if (box.scrollWidth > box.clientWidth) {
        box.tabIndex = 0;
      } else {
        box.removeAttribute("tabindex");
      }
    });
  }

  // A table already in a scroll box (div.scroll, e.g. the compliance matrix with its sticky
  // column) keeps it.
  document.addEventListener("DOMContentLoaded", function () {
    document.querySelectorAll("table").forEach(function (table) {
      if (table.parentElement.closest(".scroll")) { return; }
      var box = document.createElement("div");
      box.className = "scroll";
      table.parentNode.insertBefore(box, table);
      box.appendChild(table);
    });
    focusScrolling();
  });
  window.addEventListener("load", focusScrolling);
  window.addEventListener("resize", focusScrolling);
})();
