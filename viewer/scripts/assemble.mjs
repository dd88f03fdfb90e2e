// Inlines the bundled viewer into the page template: node assemble.mjs page.html bundle.js out.html
// The result is the template `posegeo view` fills with its data (the /*POSEGEO_DATA*/ marker).
import { readFileSync, writeFileSync } from 'node:fs';

const [template, bundle, out] = process.argv.slice(2);
if (!out) {
  console.error('usage: node assemble.mjs page.html bundle.js out.html');
  process.exit(2);
}
const page = readFileSync(template, 'utf8');
const js = readFileSync(bundle, 'utf8');
if (/<\/script|<!--/i.test(js)) {
  console.error(`${bundle}: the bundle contains "</script" or "<!--", which would end the inline script`);
  process.exit(1);
}
const marker = '/*POSEGEO_BUNDLE*/';
if (page.split(marker).length !== 2 || page.split('/*POSEGEO_DATA*/').length !== 2) {
  console.error(`${template}: expected exactly one ${marker} and one /*POSEGEO_DATA*/ marker`);
  process.exit(1);
}
if (/\b(src|href)\s*=\s*["']?(https?:)?\/\//i.test(page)) {
  console.error(`${template}: the page must not load anything from the network`);
  process.exit(1);
}
const [head, tail] = page.split(marker);
writeFileSync(out, head + js + tail);
