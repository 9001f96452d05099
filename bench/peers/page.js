// three.js renders the lab's scene (bench/peers/run.py writes spec.json) with its own
// MeshStandardMaterial under a RectAreaLight, a PMREM environment and an SH LightProbe; each
// frame's linear float read-back is POSTed to the driver, which diffs it with the lab's reference.
import * as THREE from 'three';
import { RectAreaLightUniformsLib } from 'three/addons/lights/RectAreaLightUniformsLib.js';
import { LightProbeGenerator } from 'three/addons/lights/LightProbeGenerator.js';

const post = (path, body) => fetch(path, { method: 'POST', body });
const log = (msg) => post('/log', msg);

// The lab's map (packed SLF1: RGB float, row 0 the top) as three.js's equirect texture. The lab's
// map has its centre at -Z and u = 3/4 at +X (src/mapping/equirect.h); three.js's equirectUv puts
// -Z at u = 1/4 and +X at u = 1/2 with v = 0 the bottom row: so columns are turned a quarter and
// rows flipped, exactly (no resampling).
function equirectTexture(buf, floatLinear) {
  const head = new Uint32Array(buf, 4, 3);
  const [w, h] = [head[0], head[1]];
  const src = new Float32Array(buf, 16, w * h * 3);
  const n = w * h * 4;
  const out = floatLinear ? new Float32Array(n) : new Uint16Array(n);
  for (let y = 0; y < h; ++y) {
    for (let x = 0; x < w; ++x) {
      const s = ((h - 1 - y) * w + ((x + w / 4) % w)) * 3, d = (y * w + x) * 4;
      for (let c = 0; c < 3; ++c) {
        const v = src[s + c] > 0 ? src[s + c] : 0;  // the lab reads negative texels as 0
        out[d + c] = floatLinear ? v : THREE.DataUtils.toHalfFloat(v);
      }
      out[d + 3] = floatLinear ? 1 : THREE.DataUtils.toHalfFloat(1);
    }
  }
  const t = new THREE.DataTexture(out, w, h, THREE.RGBAFormat, floatLinear ? THREE.FloatType : THREE.HalfFloatType);
  t.mapping = THREE.EquirectangularReflectionMapping;
  t.minFilter = t.magFilter = THREE.LinearFilter;
  t.generateMipmaps = false;
  t.colorSpace = THREE.NoColorSpace;
  t.needsUpdate = true;
  return t;
}

async function main() {
  const spec = await (await fetch('/spec.json')).json();
  const [W, H] = [spec.width, spec.height];
  THREE.ColorManagement.enabled = false;  // colours and texels are the lab's linear values
  const canvas = document.createElement('canvas');
  canvas.width = W;
  canvas.height = H;
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, alpha: true });
  renderer.toneMapping = THREE.NoToneMapping;
  renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
  renderer.setPixelRatio(1);
  renderer.setSize(W, H, false);
  const gl = renderer.getContext();
  const floatLinear = renderer.extensions.has('OES_texture_float_linear');
  await log(`three.js r${THREE.REVISION}; ${gl.getParameter(gl.VERSION)}; ${gl.getParameter(gl.RENDERER)}; ` +
            `EXT_color_buffer_float ${renderer.extensions.has('EXT_color_buffer_float')}; ` +
            `map texture ${floatLinear ? 'float' : 'half (no OES_texture_float_linear)'}`);
  post('/info', JSON.stringify({ three: THREE.REVISION, gl: gl.getParameter(gl.VERSION), map: floatLinear ? 'float' : 'half' }));
  RectAreaLightUniformsLib.init();

  const env = equirectTexture(await (await fetch('/env.slf')).arrayBuffer(), floatLinear);
  const pmrem = new THREE.PMREMGenerator(renderer);
  const envRT = pmrem.fromEquirectangular(env);
  // three.js's own SH path: the map onto a cube, LightProbeGenerator's projection of the cube.
  const cubeRT = new THREE.WebGLCubeRenderTarget(spec.probe_cube_size, { type: THREE.FloatType });
  cubeRT.fromEquirectangularTexture(renderer, env);
  const probe = await LightProbeGenerator.fromCubeRenderTarget(renderer, cubeRT);

  const rt = new THREE.WebGLRenderTarget(W, H, { type: THREE.FloatType, format: THREE.RGBAFormat, depthBuffer: true });
  const geometry = new THREE.SphereGeometry(spec.sphere.radius, spec.sphere.segments, spec.sphere.segments / 2);
  const pixels = new Float32Array(W * H * 4);
  for (const cell of spec.cells) {
    const scene = new THREE.Scene();
    scene.background = null;
    const material = new THREE.MeshStandardMaterial({
      color: new THREE.Color(...cell.material.color), metalness: cell.material.metalness, roughness: cell.roughness });
    const mesh = new THREE.Mesh(geometry, material);
    mesh.position.set(...spec.sphere.center);
    scene.add(mesh);
    if (cell.kind === 'rect') {
      const L = cell.light;  // width along half_u, height along half_v; lit towards -local Z
      const light = new THREE.RectAreaLight(new THREE.Color(...L.color), L.radiance, L.width, L.height);
      light.position.set(...L.position);
      light.quaternion.setFromRotationMatrix(new THREE.Matrix4().makeBasis(
        new THREE.Vector3(...L.axis_u), new THREE.Vector3(...L.axis_v), new THREE.Vector3(...L.axis_back)));
      scene.add(light);
    } else if (cell.kind === 'pmrem') {
      scene.environment = envRT.texture;
    } else if (cell.kind === 'probe') {
      scene.add(probe);
    }
    const cam = new THREE.PerspectiveCamera(spec.camera.fov_y, W / H, 0.05, 100);
    cam.position.set(...cell.camera.position);
    cam.lookAt(new THREE.Vector3(...spec.camera.target));
    renderer.setRenderTarget(rt);
    renderer.setClearColor(0x000000, 0);
    renderer.clear();
    renderer.render(scene, cam);
    renderer.readRenderTargetPixels(rt, 0, 0, W, H, pixels);
    renderer.setRenderTarget(null);
    // RGB, row 0 the top (GL's read-back starts at the bottom row).
    const rgb = new Float32Array(W * H * 3);
    for (let y = 0; y < H; ++y)
      for (let x = 0; x < W; ++x)
        for (let c = 0; c < 3; ++c) rgb[(y * W + x) * 3 + c] = pixels[((H - 1 - y) * W + x) * 4 + c];
    await post(`/result?name=${encodeURIComponent(cell.name)}&w=${W}&h=${H}`, rgb.buffer);
    material.dispose();
  }
  await post('/done', '');
}

main().catch((e) => post('/done?error=1', String(e && e.stack || e)));
