// The small part of markdown that report.md uses (eval --suite paper), turned into HTML for the
// dashboard's report tab: headings, paragraphs, pipe tables, lists, fenced code, images, inline
// code and bold. Every piece of text is escaped first, so nothing in the file passes through as
// HTML; an image is shown only if image(src, alt) gives it a URL.
'use strict';

(function () {
  const escapeHtml = (s) => s.replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' }[c]));

  // One line's inline markup. Code spans first: what they hold is shown as it is.
  function inline(text, image) {
    return text.split(/(`[^`]*`)/).map((part) => {
      if (part.length >= 2 && part.startsWith('`') && part.endsWith('`')) return `<code>${escapeHtml(part.slice(1, -1))}</code>`;
      return escapeHtml(part)
        .replace(/!\[([^\]]*)\]\(([^)\s]+)\)/g, (m, alt, src) => {
          const url = image(src, alt);
          return url ? `<img src="${escapeHtml(url)}" alt="${alt}">` : `[${alt}]`;
        })
        .replace(/\[([^\]]+)\]\(([^)\s]+)\)/g, '$1')  // links: their text (the report's are file names)
        .replace(/\*\*([^*]+)\*\*/g, '<strong>$1</strong>');
    }).join('');
  }

  // "| a | b |" -> ["a", "b"]; a backslash-escaped pipe stays in its cell.
  function cells(line) {
    const t = line.trim().replace(/^\|/, '').replace(/\|$/, '');
    return t.split(/(?<!\\)\|/).map((c) => c.trim().replace(/\\\|/g, '|'));
  }
  const isSeparator = (line) => /^\s*\|?\s*:?-{3,}:?\s*(\|\s*:?-{3,}:?\s*)*\|?\s*$/.test(line);

  function markdownToHtml(text, image = () => null) {
    const lines = String(text).replace(/\r\n?/g, '\n').split('\n');
    const out = [];
    let paragraph = [];
    const flush = () => {
      if (paragraph.length) out.push(`<p>${inline(paragraph.join(' '), image)}</p>`);
      paragraph = [];
    };
    for (let i = 0; i < lines.length; i++) {
      const line = lines[i];
      const heading = /^(#{1,6})\s+(.*?)\s*#*\s*$/.exec(line);
      if (!line.trim()) { flush(); continue; }
      if (heading) {
        flush();
        const level = heading[1].length;
        out.push(`<h${level}>${inline(heading[2], image)}</h${level}>`);
      } else if (/^\s*```/.test(line)) {
        flush();
        const code = [];
        for (i++; i < lines.length && !/^\s*```/.test(lines[i]); i++) code.push(lines[i]);
        out.push(`<pre><code>${escapeHtml(code.join('\n'))}</code></pre>`);
      } else if (/^\s*\|/.test(line) && i + 1 < lines.length && isSeparator(lines[i + 1])) {
        flush();
        const head = cells(line);
        const rows = [];
        for (i += 2; i < lines.length && /^\s*\|/.test(lines[i]); i++) rows.push(cells(lines[i]));
        i--;
        const td = (tag, c) => `<${tag}>${inline(c, image)}</${tag}>`;
        out.push('<table><thead><tr>' + head.map((c) => td('th', c)).join('') + '</tr></thead><tbody>' +
                 rows.map((r) => '<tr>' + head.map((_, k) => td('td', r[k] ?? '')).join('') + '</tr>').join('') +
                 '</tbody></table>');
      } else if (/^\s*[-*]\s+/.test(line)) {
        flush();
        const items = [];
        for (; i < lines.length && /^\s*[-*]\s+/.test(lines[i]); i++) items.push(lines[i].replace(/^\s*[-*]\s+/, ''));
        i--;
        out.push('<ul>' + items.map((t) => `<li>${inline(t, image)}</li>`).join('') + '</ul>');
      } else {
        paragraph.push(line.trim());
      }
    }
    flush();
    return out.join('\n');
  }

  window.markdownToHtml = markdownToHtml;
})();
