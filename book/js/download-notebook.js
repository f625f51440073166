// Make the theme's ".ipynb" download entry save the notebook instead of opening it as text.
// From file:// Chromium shows a linked .ipynb as JSON in a new tab; the `download` attribute
// makes it a download under the notebook's own name, offline. Without JavaScript the link
// still opens the notebook, which the browser can save.
document.addEventListener("DOMContentLoaded", () => {
  for (const link of document.querySelectorAll("a[href*='_sources/'][href$='.ipynb']")) {
    link.setAttribute("download", link.getAttribute("href").split("/").pop());
    link.removeAttribute("target");
  }
});
