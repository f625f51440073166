// The browser side of the book's live panels (suspension.widgets), part 1 of 5: numerics.
//
// Everything physical arrives as data from Python: the vehicle's matrices and their derivatives
// in the design parameters (suspension.vehicle.affine_description), the road's complex
// harmonics, the weighting filter's analog sections, the comfort scale. This module only forms
// X(p) = X0 + sum_j (p_j - p0_j) dX_j, solves small complex linear systems per frequency, sums
// harmonics (Parseval RMS, time histories) and solves small eigenproblems (symmetric: the
// undamped natural frequencies and mode shapes; general real, by Hessenberg + shifted QR: the
// damping ratios from the state matrix, each pole given to the mode its eigenvector moves).
//
// Python joins the parts into one ES module (suspension/widgets/__init__.py, _MODULES):
// uPlot (vendored, pinned in package-lock.json, defines `uPlot`), numerics.js, compute.js
// (what a panel computes from its spec), plots.js (charts, theme, hover, pins), schematic.js
// (the animated drawing) and panel.js (controls and the entry point, `export default`).

const TWO_PI = 2 * Math.PI;

// ---------------------------------------------------------------------------------------------
// Numerics (exported for the tests)

/** The matrices of the design `values` (one number per parameter of `vehicle`). */
export function formMatrices(vehicle, values) {
  const out = {};
  for (const key of ["M", "C", "K", "F", "S0", "S1", "S2", "D"]) {
    const base = vehicle[key];
    const derivatives = vehicle["d" + key];
    out[key] = base.map((row, i) =>
      row.map((x0, j) => {
        let x = x0;
        for (let p = 0; p < values.length; p++) {
          const change = values[p] - vehicle.values[p];
          if (change !== 0) x += change * derivatives[p][i][j];
        }
        return x;
      }),
    );
  }
  return out;
}

/** Solve the complex n x n system (Are + j Aim) x = b in place (partial pivoting); x in b. */
export function solveComplex(Are, Aim, bre, bim, n) {
  for (let k = 0; k < n; k++) {
    let pivot = k;
    let best = -1;
    for (let i = k; i < n; i++) {
      const size = Math.hypot(Are[i * n + k], Aim[i * n + k]);
      if (size > best) {
        best = size;
        pivot = i;
      }
    }
    if (pivot !== k) {
      for (let j = 0; j < n; j++) {
        let t = Are[k * n + j];
        Are[k * n + j] = Are[pivot * n + j];
        Are[pivot * n + j] = t;
        t = Aim[k * n + j];
        Aim[k * n + j] = Aim[pivot * n + j];
        Aim[pivot * n + j] = t;
      }
      let t = bre[k];
      bre[k] = bre[pivot];
      bre[pivot] = t;
      t = bim[k];
      bim[k] = bim[pivot];
      bim[pivot] = t;
    }
    const pr = Are[k * n + k];
    const pi = Aim[k * n + k];
    const norm = pr * pr + pi * pi;
    for (let i = k + 1; i < n; i++) {
      const ar = Are[i * n + k];
      const ai = Aim[i * n + k];
      if (ar === 0 && ai === 0) continue;
      const fr = (ar * pr + ai * pi) / norm; // factor = a_ik / a_kk
      const fi = (ai * pr - ar * pi) / norm;
      for (let j = k; j < n; j++) {
        const kr = Are[k * n + j];
        const ki = Aim[k * n + j];
        Are[i * n + j] -= fr * kr - fi * ki;
        Aim[i * n + j] -= fr * ki + fi * kr;
      }
      const br = bre[k];
      const bi = bim[k];
      bre[i] -= fr * br - fi * bi;
      bim[i] -= fr * bi + fi * br;
    }
  }
  for (let k = n - 1; k >= 0; k--) {
    let sr = bre[k];
    let si = bim[k];
    for (let j = k + 1; j < n; j++) {
      const ar = Are[k * n + j];
      const ai = Aim[k * n + j];
      sr -= ar * bre[j] - ai * bim[j];
      si -= ar * bim[j] + ai * bre[j];
    }
    const pr = Are[k * n + k];
    const pi = Aim[k * n + k];
    const norm = pr * pr + pi * pi;
    bre[k] = (sr * pr + si * pi) / norm;
    bim[k] = (si * pr - sr * pi) / norm;
  }
}

/**
 * Complex response of the outputs `rows` (indices into the vehicle's outputs) to a unit road
 * height at the front tyre, at `frequencies` (Hz); input i is delayed by offsets[i] / velocity.
 * `inputs` (optional, one boolean per input) keeps only the inputs marked true: the response
 * to a unit harmonic on one road track. Returns {re: [Float64Array per row], im: [...]}.
 */
export function frequencyResponse(matrices, offsets, velocity, frequencies, rows, inputs = null) {
  const { M, C, K, F, S0, S1, S2, D } = matrices;
  const n = M.length;
  const m = F[0].length;
  const H = frequencies.length;
  const re = rows.map(() => new Float64Array(H));
  const im = rows.map(() => new Float64Array(H));
  const Are = new Float64Array(n * n);
  const Aim = new Float64Array(n * n);
  const zr = new Float64Array(n);
  const zi = new Float64Array(n);
  const qr = new Float64Array(m);
  const qi = new Float64Array(m);
  for (let h = 0; h < H; h++) {
    const w = TWO_PI * frequencies[h];
    const w2 = w * w;
    for (let i = 0; i < m; i++) {
      const phase = offsets[i] === 0 ? 0 : (-w * offsets[i]) / velocity;
      const on = inputs === null || inputs[i] ? 1 : 0;
      qr[i] = on * Math.cos(phase);
      qi[i] = on * Math.sin(phase);
    }
    for (let i = 0; i < n; i++) {
      for (let j = 0; j < n; j++) {
        Are[i * n + j] = K[i][j] - w2 * M[i][j];
        Aim[i * n + j] = w * C[i][j];
      }
      let fr = 0;
      let fi = 0;
      for (let k = 0; k < m; k++) {
        fr += F[i][k] * qr[k];
        fi += F[i][k] * qi[k];
      }
      zr[i] = fr;
      zi[i] = fi;
    }
    solveComplex(Are, Aim, zr, zi, n);
    rows.forEach((row, r) => {
      let yr = 0;
      let yi = 0;
      for (let k = 0; k < m; k++) {
        yr += D[row][k] * qr[k];
        yi += D[row][k] * qi[k];
      }
      for (let j = 0; j < n; j++) {
        const gr = S0[row][j] - w2 * S2[row][j];
        const gi = w * S1[row][j];
        yr += gr * zr[j] - gi * zi[j];
        yi += gr * zi[j] + gi * zr[j];
      }
      re[r][h] = yr;
      im[r][h] = yi;
    });
  }
  return { re, im };
}

/** Complex gain of a cascade of analog sections [[num, den], ...] (polynomials in s, rad/s). */
export function sectionsGain(sections, frequencies) {
  const H = frequencies.length;
  const re = new Float64Array(H).fill(1);
  const im = new Float64Array(H);
  const polyval = (coefficients, sr, si) => {
    let vr = 0;
    let vi = 0;
    for (const c of coefficients) {
      const t = vr * sr - vi * si + c;
      vi = vr * si + vi * sr;
      vr = t;
    }
    return [vr, vi];
  };
  for (let h = 0; h < H; h++) {
    const si = TWO_PI * frequencies[h];
    for (const [num, den] of sections) {
      const [nr, ni] = polyval(num, 0, si);
      const [dr, di] = polyval(den, 0, si);
      const norm = dr * dr + di * di;
      const gr = (nr * dr + ni * di) / norm;
      const gi = (ni * dr - nr * di) / norm;
      const t = re[h] * gr - im[h] * gi;
      im[h] = re[h] * gi + im[h] * gr;
      re[h] = t;
    }
  }
  return { re, im };
}

/** Steady-state RMS by Parseval: sqrt(sum_i |Y_i a_i|^2 / 2). */
export function parsevalRms(yre, yim, are, aim) {
  let sum = 0;
  for (let i = 0; i < yre.length; i++) {
    const cr = yre[i] * are[i] - yim[i] * aim[i];
    const ci = yre[i] * aim[i] + yim[i] * are[i];
    sum += cr * cr + ci * ci;
  }
  return Math.sqrt(sum / 2);
}

/**
 * Steady-state RMS by Parseval for inputs on several partially coherent tracks: per harmonic h
 * the mean square sum_s sum_t H_s S_st conj(H_t), with `responses[t]` = {re, im} the outputs'
 * responses to a unit harmonic on track t (rows as frequencyResponse gives them) and
 * `spectra` = {re, im}, each [s][t][h], the tracks' spectral matrix per harmonic (m^2, as the
 * road's description gives it). With one track and S = |a|^2 / 2 this is parsevalRms.
 */
export function spectralRms(responses, spectra) {
  const T = responses.length;
  const R = responses[0].re.length;
  const out = new Float64Array(R);
  for (let r = 0; r < R; r++) {
    let sum = 0;
    const H = responses[0].re[r].length;
    for (let h = 0; h < H; h++) {
      for (let s = 0; s < T; s++) {
        const ar = responses[s].re[r][h];
        const ai = responses[s].im[r][h];
        for (let t = 0; t < T; t++) {
          // Re(H_s S_st conj(H_t))
          const br = responses[t].re[r][h];
          const bi = -responses[t].im[r][h];
          const sr = spectra.re[s][t][h];
          const si = spectra.im[s][t][h];
          const xr = ar * sr - ai * si;
          const xi = ar * si + ai * sr;
          sum += xr * br - xi * bi;
        }
      }
    }
    out[r] = Math.sqrt(Math.max(sum, 0));
  }
  return Array.from(out);
}

/**
 * Steady-state time histories y_r(t_k) = Re sum_i Y_ri a_i exp(j w_i t_k) on the uniform grid
 * t_k = t0 + k dt (k < count), for every output r at once. Each harmonic's exp(j w dt) rotation
 * is applied by complex multiplication, re-anchored with cos/sin every 64 samples.
 */
export function synthesize(responses, are, aim, omega, t0, dt, count) {
  const R = responses.re.length;
  const out = Array.from({ length: R }, () => new Float64Array(count));
  const cr = new Float64Array(R);
  const ci = new Float64Array(R);
  for (let i = 0; i < omega.length; i++) {
    for (let r = 0; r < R; r++) {
      const yr = responses.re[r][i];
      const yi = responses.im[r][i];
      cr[r] = yr * are[i] - yi * aim[i];
      ci[r] = yr * aim[i] + yi * are[i];
    }
    const stepR = Math.cos(omega[i] * dt);
    const stepI = Math.sin(omega[i] * dt);
    let er = 0;
    let ei = 0;
    for (let k = 0; k < count; k++) {
      if (k % 64 === 0) {
        const phase = omega[i] * (t0 + k * dt);
        er = Math.cos(phase);
        ei = Math.sin(phase);
      }
      for (let r = 0; r < R; r++) out[r][k] += cr[r] * er - ci[r] * ei;
      const t = er * stepR - ei * stepI;
      ei = er * stepI + ei * stepR;
      er = t;
    }
  }
  return out;
}

/** RMS of the samples of y from index `start` on. */
export function sampleRms(y, start = 0) {
  let sum = 0;
  for (let k = start; k < y.length; k++) sum += y[k] * y[k];
  return Math.sqrt(sum / (y.length - start));
}

/** Undamped natural frequencies (Hz) of K v = w^2 M v, M symmetric positive definite. */
export function naturalFrequencies(M, K) {
  return modeShapes(M, K).frequencies;
}

/**
 * Balance the real n x n matrix a (array of rows, in place) by powers of 2 (EISPACK balanc):
 * a diagonal similarity that makes row and column norms comparable; eigenvalues unchanged.
 */
function balance(a) {
  const n = a.length;
  const RADIX = 2;
  let done = false;
  while (!done) {
    done = true;
    for (let i = 0; i < n; i++) {
      let r = 0;
      let c = 0;
      for (let j = 0; j < n; j++) {
        if (j !== i) {
          c += Math.abs(a[j][i]);
          r += Math.abs(a[i][j]);
        }
      }
      if (c !== 0 && r !== 0) {
        let g = r / RADIX;
        let f = 1;
        const s = c + r;
        while (c < g) {
          f *= RADIX;
          c *= RADIX * RADIX;
        }
        g = r * RADIX;
        while (c > g) {
          f /= RADIX;
          c /= RADIX * RADIX;
        }
        if ((c + r) / f < 0.95 * s) {
          done = false;
          for (let j = 0; j < n; j++) a[i][j] /= f;
          for (let j = 0; j < n; j++) a[j][i] *= f;
        }
      }
    }
  }
}

/** Reduce a (array of rows, in place) to upper Hessenberg form by Householder reflections. */
function hessenberg(a) {
  const n = a.length;
  const v = new Float64Array(n);
  for (let k = 0; k < n - 2; k++) {
    let scale = 0;
    for (let i = k + 1; i < n; i++) scale += Math.abs(a[i][k]);
    if (scale === 0) continue;
    let h = 0;
    for (let i = k + 1; i < n; i++) {
      v[i] = a[i][k] / scale;
      h += v[i] * v[i];
    }
    const g = v[k + 1] > 0 ? -Math.sqrt(h) : Math.sqrt(h);
    h -= v[k + 1] * g; // v^T v / 2 of v = x - g e1
    v[k + 1] -= g;
    // a <- P a P with P = I - v v^T / h
    for (let j = 0; j < n; j++) {
      let f = 0;
      for (let i = k + 1; i < n; i++) f += v[i] * a[i][j];
      f /= h;
      for (let i = k + 1; i < n; i++) a[i][j] -= f * v[i];
    }
    for (let i = 0; i < n; i++) {
      let f = 0;
      for (let j = k + 1; j < n; j++) f += a[i][j] * v[j];
      f /= h;
      for (let j = k + 1; j < n; j++) a[i][j] -= f * v[j];
    }
    a[k + 1][k] = scale * g;
    for (let i = k + 2; i < n; i++) a[i][k] = 0;
  }
}

/**
 * Eigenvalues of the upper Hessenberg matrix a (array of rows, destroyed) by the Francis
 * double-shift QR iteration (EISPACK hqr). Returns {re, im}; a complex pair is stored as
 * (x + j y, x - j y), a real eigenvalue has im exactly 0.
 */
function hessenbergEigenvalues(a) {
  const n = a.length;
  const re = new Float64Array(n);
  const im = new Float64Array(n);
  let anorm = 0;
  for (let i = 0; i < n; i++) {
    for (let j = Math.max(i - 1, 0); j < n; j++) anorm += Math.abs(a[i][j]);
  }
  let nn = n - 1;
  let t = 0;
  let p = 0;
  let q = 0;
  let r = 0;
  let x;
  let y;
  let z;
  let w;
  while (nn >= 0) {
    let its = 0;
    let l;
    do {
      for (l = nn; l >= 1; l--) {
        const s = Math.abs(a[l - 1][l - 1]) + Math.abs(a[l][l]);
        if (Math.abs(a[l][l - 1]) <= Number.EPSILON * (s === 0 ? anorm : s)) {
          a[l][l - 1] = 0;
          break;
        }
      }
      x = a[nn][nn];
      if (l === nn) {
        re[nn] = x + t; // one real root
        im[nn] = 0;
        nn -= 1;
      } else {
        y = a[nn - 1][nn - 1];
        w = a[nn][nn - 1] * a[nn - 1][nn];
        if (l === nn - 1) {
          // a 2 x 2 block: two roots
          p = 0.5 * (y - x);
          q = p * p + w;
          z = Math.sqrt(Math.abs(q));
          x += t;
          if (q >= 0) {
            z = p + (p >= 0 ? Math.abs(z) : -Math.abs(z));
            re[nn - 1] = x + z;
            re[nn] = z !== 0 ? x - w / z : x + z;
            im[nn - 1] = 0;
            im[nn] = 0;
          } else {
            re[nn - 1] = x + p;
            re[nn] = x + p;
            im[nn - 1] = z;
            im[nn] = -z;
          }
          nn -= 2;
        } else {
          if (its === 60) throw new Error("eigenvalues: the QR iteration did not converge");
          if (its === 10 || its === 20) {
            // an exceptional shift
            t += x;
            for (let i = 0; i <= nn; i++) a[i][i] -= x;
            const s = Math.abs(a[nn][nn - 1]) + Math.abs(a[nn - 1][nn - 2]);
            x = 0.75 * s;
            y = x;
            w = -0.4375 * s * s;
          }
          its += 1;
          let m;
          for (m = nn - 2; m >= l; m--) {
            z = a[m][m];
            r = x - z;
            const s0 = y - z;
            p = (r * s0 - w) / a[m + 1][m] + a[m][m + 1];
            q = a[m + 1][m + 1] - z - r - s0;
            r = a[m + 2][m + 1];
            const s = Math.abs(p) + Math.abs(q) + Math.abs(r);
            p /= s;
            q /= s;
            r /= s;
            if (m === l) break;
            const u = Math.abs(a[m][m - 1]) * (Math.abs(q) + Math.abs(r));
            const v = Math.abs(p) * (Math.abs(a[m - 1][m - 1]) + Math.abs(z)
              + Math.abs(a[m + 1][m + 1]));
            if (u <= Number.EPSILON * v) break;
          }
          for (let i = m + 2; i <= nn; i++) {
            a[i][i - 2] = 0;
            if (i !== m + 2) a[i][i - 3] = 0;
          }
          for (let k = m; k <= nn - 1; k++) {
            if (k !== m) {
              p = a[k][k - 1];
              q = a[k + 1][k - 1];
              r = k !== nn - 1 ? a[k + 2][k - 1] : 0;
              x = Math.abs(p) + Math.abs(q) + Math.abs(r);
              if (x !== 0) {
                p /= x;
                q /= x;
                r /= x;
              }
            }
            const s = (p >= 0 ? 1 : -1) * Math.sqrt(p * p + q * q + r * r);
            if (s !== 0) {
              if (k === m) {
                if (l !== m) a[k][k - 1] = -a[k][k - 1];
              } else {
                a[k][k - 1] = -s * x;
              }
              p += s;
              x = p / s;
              y = q / s;
              z = r / s;
              q /= p;
              r /= p;
              for (let j = k; j <= nn; j++) {
                p = a[k][j] + q * a[k + 1][j];
                if (k !== nn - 1) {
                  p += r * a[k + 2][j];
                  a[k + 2][j] -= p * z;
                }
                a[k + 1][j] -= p * y;
                a[k][j] -= p * x;
              }
              const mmin = nn < k + 3 ? nn : k + 3;
              for (let i = l; i <= mmin; i++) {
                p = x * a[i][k] + y * a[i][k + 1];
                if (k !== nn - 1) {
                  p += z * a[i][k + 2];
                  a[i][k + 2] -= p * r;
                }
                a[i][k + 1] -= p * q;
                a[i][k] -= p;
              }
            }
          }
        }
      }
    } while (l < nn - 1);
  }
  return { re, im };
}

/**
 * Eigenvalues of the real n x n matrix A (array of rows; small n): balancing, Householder
 * reduction to Hessenberg form and the shifted QR iteration. Returns {re, im} (unordered).
 */
export function eigenvalues(A) {
  const a = A.map((row) => Array.from(row));
  balance(a);
  hessenberg(a);
  return hessenbergEigenvalues(a);
}

/** Solve M X = B for X (M n x n, B n x m; arrays of rows) by Gaussian elimination. */
function solveReal(M, B) {
  const n = M.length;
  const a = M.map((row) => row.slice());
  const x = B.map((row) => row.slice());
  for (let k = 0; k < n; k++) {
    let pivot = k;
    for (let i = k + 1; i < n; i++) if (Math.abs(a[i][k]) > Math.abs(a[pivot][k])) pivot = i;
    [a[k], a[pivot]] = [a[pivot], a[k]];
    [x[k], x[pivot]] = [x[pivot], x[k]];
    for (let i = k + 1; i < n; i++) {
      const f = a[i][k] / a[k][k];
      if (f === 0) continue;
      for (let j = k; j < n; j++) a[i][j] -= f * a[k][j];
      for (let j = 0; j < x[i].length; j++) x[i][j] -= f * x[k][j];
    }
  }
  for (let k = n - 1; k >= 0; k--) {
    for (let j = 0; j < x[k].length; j++) {
      let s = x[k][j];
      for (let i = k + 1; i < n; i++) s -= a[k][i] * x[i][j];
      x[k][j] = s / a[k][k];
    }
  }
  return x;
}

/** The first-order state matrix A = [[0, I], [-M^-1 K, -M^-1 C]] of M z'' + C z' + K z = 0. */
export function stateMatrix(M, C, K) {
  const n = M.length;
  const stiffness = solveReal(M, K);
  const damping = solveReal(M, C);
  return Array.from({ length: 2 * n }, (_, i) =>
    Array.from({ length: 2 * n }, (_, j) => {
      if (i < n) return j === n + i ? 1 : 0;
      return j < n ? -stiffness[i - n][j] : -damping[i - n][j - n];
    }),
  );
}

/**
 * Damped modes of M z'' + C z' + K z = 0 from the eigenvalues s of its state matrix: each complex
 * pair is one mode with omega_n = |s| and zeta = -Re s / |s|; each real eigenvalue (an
 * overdamped mode gives two) counts as its own mode with zeta = 1. Ascending in omega_n.
 * Returns {frequencies (Hz), ratios}.
 */
export function dampedModes(M, C, K) {
  const { re, im } = eigenvalues(stateMatrix(M, C, K));
  const poles = [];
  for (let i = 0; i < re.length; i++) if (im[i] >= 0) poles.push([re[i], im[i]]);
  const modes = poles.map(([x, y]) => [Math.hypot(x, y), x]).sort((u, v) => u[0] - v[0]);
  return {
    frequencies: modes.map(([omega]) => omega / TWO_PI),
    ratios: modes.map(([omega, x]) => -x / omega),
  };
}

/** The bands of a comfort scale [[low, high|null, label], ...] that contain value. */
export function comfortBands(scale, value) {
  return scale.filter(([low, high]) => low <= value && (high === null || value < high));
}

/**
 * Eigenvalues and eigenvectors of the symmetric matrix A (array of rows) by cyclic Jacobi.
 * Returns {values (ascending), vectors (vectors[k] belongs to values[k], unit length)}.
 */
export function symmetricEigen(A) {
  const n = A.length;
  const a = A.map((row) => row.slice());
  const v = A.map((row, i) => row.map((_, j) => (i === j ? 1 : 0)));
  for (let sweep = 0; sweep < 100; sweep++) {
    let off = 0;
    let diagonal = 0;
    for (let i = 0; i < n; i++) {
      diagonal += a[i][i] * a[i][i];
      for (let j = i + 1; j < n; j++) off += a[i][j] * a[i][j];
    }
    if (off <= 1e-32 * diagonal) break;
    for (let p = 0; p < n; p++) {
      for (let q = p + 1; q < n; q++) {
        if (a[p][q] === 0) continue;
        const theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
        const c = 1 / Math.sqrt(t * t + 1);
        const s = t * c;
        for (let k = 0; k < n; k++) {
          const akp = a[k][p];
          const akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
          const vkp = v[k][p];
          const vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
        for (let k = 0; k < n; k++) {
          const apk = a[p][k];
          const aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
      }
    }
  }
  const order = a.map((_, i) => i).sort((i, j) => a[i][i] - a[j][j]);
  return { values: order.map((i) => a[i][i]), vectors: order.map((i) => v.map((row) => row[i])) };
}

/**
 * Undamped modes of K v = w^2 M v: {frequencies (Hz, ascending), shapes (shapes[k] the k-th
 * mode's coordinates, M-orthonormal: shapes[k]^T M shapes[k] = 1)}.
 */
export function modeShapes(M, K) {
  const n = M.length;
  const L = M.map((row) => row.map(() => 0)); // M = L L^T
  for (let i = 0; i < n; i++) {
    for (let j = 0; j <= i; j++) {
      let s = M[i][j];
      for (let k = 0; k < j; k++) s -= L[i][k] * L[j][k];
      L[i][j] = i === j ? Math.sqrt(s) : s / L[j][j];
    }
  }
  const solveLower = (b) => {
    const x = b.slice();
    for (let i = 0; i < n; i++) {
      for (let k = 0; k < i; k++) x[i] -= L[i][k] * x[k];
      x[i] /= L[i][i];
    }
    return x;
  };
  const solveUpper = (b) => { // L^T x = b
    const x = b.slice();
    for (let i = n - 1; i >= 0; i--) {
      for (let k = i + 1; k < n; k++) x[i] -= L[k][i] * x[k];
      x[i] /= L[i][i];
    }
    return x;
  };
  const columns = [];
  for (let j = 0; j < n; j++) columns.push(solveLower(K.map((row) => row[j])));
  const B = Array.from({ length: n }, (_, i) => columns.map((column) => column[i]));
  const A = B.map((row) => solveLower(row)); // L^-1 K L^-T
  const { values, vectors } = symmetricEigen(A);
  return {
    frequencies: values.map((lambda) => Math.sqrt(Math.max(lambda, 0)) / TWO_PI),
    shapes: vectors.map(solveUpper),
  };
}

/**
 * Name each mode after the coordinate that carries most of its kinetic energy, one name per
 * coordinate: the assignment of coordinates to modes with the largest total energy fraction
 * (every permutation tried for up to 6 modes, greedy beyond). `names` maps a coordinate
 * (`coordinates[j]`) to its mode's name; a coordinate without one gives "mode k".
 */
export function modeNames(M, shapes, coordinates, names) {
  const n = shapes.length;
  const energy = shapes.map((phi) => {
    const e = phi.map((x, j) => Math.abs(x * M[j].reduce((s, m, k) => s + m * phi[k], 0)));
    const total = e.reduce((s, x) => s + x, 0) || 1;
    return e.map((x) => x / total);
  });
  let best = null;
  let bestScore = -1;
  if (n <= 6) {
    const permute = (chosen, used) => {
      if (chosen.length === n) {
        const score = chosen.reduce((s, j, k) => s + energy[k][j], 0);
        if (score > bestScore + 1e-12) {
          bestScore = score;
          best = chosen.slice();
        }
        return;
      }
      for (let j = 0; j < n; j++) {
        if (used[j]) continue;
        used[j] = true;
        chosen.push(j);
        permute(chosen, used);
        chosen.pop();
        used[j] = false;
      }
    };
    permute([], new Array(n).fill(false));
  } else {
    const used = new Array(n).fill(false);
    best = energy.map((row) => {
      let j = row.findIndex((_, i) => !used[i]);
      row.forEach((x, i) => { if (!used[i] && x > row[j]) j = i; });
      used[j] = true;
      return j;
    });
  }
  return best.map((j, k) => (names && names[coordinates[j]]) || `mode ${k + 1}`);
}

/**
 * The damping of each undamped mode (shapes from modeShapes): the eigenvalues s of the state
 * matrix (Im s >= 0) go to the modes their eigenvectors move (M-weighted projection on the mode
 * shapes), a complex pole alone, real poles two to a mode, in the assignment with the largest
 * total projection. A mode with a complex pole has
 * zeta = -Re s / |s|; one with two real poles is overdamped (each real pole counts as zeta = 1,
 * as suspension.linear.damped_modes counts it). Returns [{ratio, kind: "pair" | "overdamped" |
 * "real", poles: [[re, im], ...]}] in the order of the shapes.
 */
export function modeDamping(M, C, K, shapes) {
  const n = M.length;
  const A = stateMatrix(M, C, K);
  const { re, im } = eigenvalues(A);
  const poles = [];
  for (let i = 0; i < re.length; i++) if (im[i] >= 0) poles.push([re[i], im[i]]);
  const N = 2 * n;
  const weights = poles.map(([x, y]) => {
    // inverse iteration on A - s' I, s' a hair beside s: the eigenvector of s
    const size = Math.hypot(x, y) || 1;
    const sx = x + 1e-9 * size;
    const Are = new Float64Array(N * N);
    const Aim = new Float64Array(N * N);
    let vr = new Float64Array(N).fill(1);
    let vi = new Float64Array(N);
    for (let pass = 0; pass < 2; pass++) {
      for (let i = 0; i < N; i++) {
        for (let j = 0; j < N; j++) {
          Are[i * N + j] = A[i][j] - (i === j ? sx : 0);
          Aim[i * N + j] = i === j ? -y : 0;
        }
      }
      solveComplex(Are, Aim, vr, vi, N);
      let norm = 0;
      for (let i = 0; i < N; i++) norm = Math.max(norm, Math.hypot(vr[i], vi[i]));
      vr = vr.map((v) => v / norm);
      vi = vi.map((v) => v / norm);
    }
    const w = shapes.map((phi) => {
      let pr = 0;
      let pi = 0;
      for (let j = 0; j < n; j++) {
        let m = 0;
        for (let k = 0; k < n; k++) m += M[j][k] * phi[k];
        pr += m * vr[j];
        pi += m * vi[j];
      }
      return pr * pr + pi * pi;
    });
    const total = w.reduce((s, v) => s + v, 0) || 1;
    return w.map((v) => v / total);
  });
  // the assignment with the largest total weight (every one tried: at most 8 poles, 4 modes)
  const modeOf = new Array(poles.length).fill(-1);
  const load = shapes.map(() => ({ pair: 0, real: 0 }));
  const fits = (i, k) => (poles[i][1] === 0
    ? load[k].pair === 0 && load[k].real < 2
    : load[k].pair === 0 && load[k].real === 0);
  let best = null;
  let bestScore = -1;
  const search = (i, score) => {
    if (i === poles.length) {
      if (score > bestScore + 1e-12) {
        bestScore = score;
        best = modeOf.slice();
      }
      return;
    }
    const kind = poles[i][1] === 0 ? "real" : "pair";
    for (let k = 0; k < shapes.length; k++) {
      if (!fits(i, k)) continue;
      modeOf[i] = k;
      load[k][kind] += 1;
      search(i + 1, score + weights[i][k]);
      load[k][kind] -= 1;
      modeOf[i] = -1;
    }
  };
  search(0, 0);
  best.forEach((k, i) => { modeOf[i] = k; });
  return shapes.map((_, k) => {
    const mine = poles.filter((_, i) => modeOf[i] === k);
    const pair = mine.find(([, y]) => y !== 0);
    if (pair) {
      return { ratio: -pair[0] / Math.hypot(pair[0], pair[1]), kind: "pair", poles: mine };
    }
    return { ratio: 1, kind: mine.length >= 2 ? "overdamped" : "real", poles: mine };
  });
}

/**
 * Orthographic projection of points (rows [x, y, z], each axis scaled to [-1, 1] by `box`
 * [[low, high] per axis]) seen from `azimuth` about the vertical z axis and `elevation` above
 * the x-y plane (radians). Returns rows [right, up, depth] (depth: larger is nearer).
 */
export function project(points, box, azimuth, elevation) {
  const ca = Math.cos(azimuth);
  const sa = Math.sin(azimuth);
  const ce = Math.cos(elevation);
  const se = Math.sin(elevation);
  return points.map((point) => {
    const [x, y, z] = point.map((v, k) => (2 * (v - box[k][0])) / (box[k][1] - box[k][0] || 1) - 1);
    const right = ca * x - sa * y;
    const toward = sa * x + ca * y; // horizontal, away from the viewer
    return [right, ce * z - se * toward, se * z - ce * toward];
  });
}

/** A "nice" number near x: 1, 2 or 5 times a power of ten, not above x. */
export function niceBelow(x) {
  if (!(x > 0) || !Number.isFinite(x)) return 1;
  const power = 10 ** Math.floor(Math.log10(x));
  const mantissa = x / power;
  return (mantissa >= 5 ? 5 : mantissa >= 2 ? 2 : 1) * power;
}
