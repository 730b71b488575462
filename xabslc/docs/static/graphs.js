// Graphs keep their natural size: a large one is panned (drag, scroll bars) and zoomed
// (the buttons, or ctrl + wheel) inside its frame instead of being shrunk to the page width.
"use strict";

function zoomable(figure) {
  const svg = figure.querySelector("svg");
  if (!svg) return;
  const box = svg.viewBox.baseVal;
  if (!box || !box.width) return;
  const frame = document.createElement("div");
  frame.className = "graph-frame";
  svg.replaceWith(frame);
  frame.appendChild(svg);
  let scale = 1;
  const pt = 4 / 3;  // graphviz sizes are in points; CSS pixels are 3/4 of a point
  function apply(newScale, focusX, focusY) {
    const old = scale;
    scale = Math.min(4, Math.max(0.1, newScale));
    svg.setAttribute("width", `${box.width * pt * scale}px`);
    svg.setAttribute("height", `${box.height * pt * scale}px`);
    if (focusX !== undefined) {  // keep the point under the pointer in place
      frame.scrollLeft = (frame.scrollLeft + focusX) * (scale / old) - focusX;
      frame.scrollTop = (frame.scrollTop + focusY) * (scale / old) - focusY;
    }
    label.textContent = `${Math.round(scale * 100)}%`;
  }
  const tools = document.createElement("div");
  tools.className = "graph-tools";
  const label = document.createElement("span");
  for (const [text, title, action] of [
    ["\u2212", "zoom out", () => apply(scale / 1.25)],
    ["+", "zoom in", () => apply(scale * 1.25)],
    ["fit", "fit the width", () => apply(frame.clientWidth / (box.width * pt))],
    ["100%", "natural size", () => apply(1)],
  ]) {
    const button = document.createElement("button");
    button.type = "button";
    button.textContent = text;
    button.title = title;
    button.addEventListener("click", action);
    tools.appendChild(button);
  }
  tools.appendChild(label);
  figure.insertBefore(tools, frame);
  frame.addEventListener("wheel", (event) => {
    if (!event.ctrlKey) return;
    event.preventDefault();
    const rect = frame.getBoundingClientRect();
    apply(scale * (event.deltaY < 0 ? 1.1 : 1 / 1.1), event.clientX - rect.left,
      event.clientY - rect.top);
  }, { passive: false });
  let drag = null;
  frame.addEventListener("pointerdown", (event) => {
    if (event.target.closest("a")) return;  // states and arrows stay clickable
    drag = { x: event.clientX, y: event.clientY, left: frame.scrollLeft, top: frame.scrollTop };
    frame.classList.add("dragging");
  });
  window.addEventListener("pointermove", (event) => {
    if (!drag) return;
    frame.scrollLeft = drag.left - (event.clientX - drag.x);
    frame.scrollTop = drag.top - (event.clientY - drag.y);
  });
  window.addEventListener("pointerup", () => {
    drag = null;
    frame.classList.remove("dragging");
  });
  apply(1);
}

document.querySelectorAll("figure.graph").forEach(zoomable);
