// Writes the release wasm LZMA-compressed, as base64 in a module beside it
// (web/pkg/procrustes_wasm_lzma.js, default export; web/src/lib/wasm.ts decodes it), which every
// build inlines as it is. The pages inline the wasm as base64, and base64 of raw wasm compresses badly under
// the page's own gzip; of the compressors a build machine has, LZMA gives the smallest stream
// (measured on this wasm: 63.1 KB against 78.2 KB for DEFLATE level 9), and its decoder is small.
//
// The stream is an ".lzma" file ("LZMA alone": props, dictionary size, decoded size) from
// liblzma, through xz(1) or else Python's lzma module, with lc=3, lp=0, pb=0 (the smallest on
// this wasm). liblzma writes "size unknown"; the decoded size is written into the header, which
// the decoder reads to size its output.
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const path = fileURLToPath(new URL('../web/pkg/procrustes_wasm_bg.wasm', import.meta.url));
const wasm = readFileSync(path);

function compress() {
  try {
    return execFileSync('xz', ['--format=lzma', '--lzma1=preset=9e,lc=3,lp=0,pb=0', '--stdout', path], {
      maxBuffer: 64 << 20,
    });
  } catch (e) {
    if (e.code !== 'ENOENT') throw e;
  }
  const py =
    'import lzma,sys;d=sys.stdin.buffer.read();sys.stdout.buffer.write(lzma.compress(d,format=lzma.FORMAT_ALONE,' +
    'filters=[{"id":lzma.FILTER_LZMA1,"preset":9|lzma.PRESET_EXTREME,"lc":3,"lp":0,"pb":0}]))';
  return execFileSync('python3', ['-c', py], { input: wasm, maxBuffer: 64 << 20 });
}

const packed = Buffer.from(compress());
if (packed.length < 13 || packed[0] !== 3) throw new Error('wasm-lzma: not an LZMA stream with lc=3, lp=0, pb=0');
packed.writeBigUInt64LE(BigInt(wasm.length), 5);
const out = (name, text) => writeFileSync(new URL(`../web/pkg/${name}`, import.meta.url), text);
out('procrustes_wasm_lzma.js', `export default ${JSON.stringify(packed.toString('base64'))};\n`);
out('procrustes_wasm_lzma.d.ts', '/** The release wasm, LZMA-compressed, in base64 (scripts/wasm-lzma.mjs). */\ndeclare const lzmaBase64: string;\nexport default lzmaBase64;\n');
console.log(`wasm: ${(packed.length / 1024).toFixed(1)} KB LZMA for inlining`);
