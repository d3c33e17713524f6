// The ground, a road along the model's x axis (the heading at yaw 0) with distance marks, and the lights.
// Built directly in three.js axes (y up): model x -> three x, model y (right) -> three z.
import * as THREE from "three";

function label(text: string): THREE.Sprite {
  const canvas = document.createElement("canvas");
  canvas.width = 128;
  canvas.height = 64;
  const ctx = canvas.getContext("2d")!;
  ctx.fillStyle = "#ffffff";
  ctx.font = "bold 40px sans-serif";
  ctx.textAlign = "center";
  ctx.textBaseline = "middle";
  ctx.fillText(text, 64, 32);
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(canvas) }));
  sprite.scale.set(1.2, 0.6, 1);
  return sprite;
}

export function buildWorld(scene: THREE.Scene, roadLength_m = 1000, markEvery_m = 10): void {
  scene.background = new THREE.Color(0x9cc7e8);
  scene.fog = new THREE.Fog(0x9cc7e8, 60, 250);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x556644, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.4);
  sun.position.set(-20, 40, -10);
  scene.add(sun);

  const ground = new THREE.Mesh(
    new THREE.PlaneGeometry(4000, 4000),
    new THREE.MeshStandardMaterial({ color: 0x6d8f5a, roughness: 1 }),
  );
  ground.rotation.x = -Math.PI / 2;
  scene.add(ground);

  const roadWidth_m = 4;
  const road = new THREE.Mesh(
    new THREE.PlaneGeometry(roadLength_m + 100, roadWidth_m),
    new THREE.MeshStandardMaterial({ color: 0x555555, roughness: 0.9 }),
  );
  road.rotation.x = -Math.PI / 2;
  road.position.set(roadLength_m / 2, 0.002, 0);
  scene.add(road);

  const white = new THREE.MeshBasicMaterial({ color: 0xffffff });
  for (let x = 0; x <= roadLength_m; x += markEvery_m) {
    const mark = new THREE.Mesh(new THREE.BoxGeometry(0.15, 0.004, roadWidth_m), white);
    mark.position.set(x, 0.004, 0);
    scene.add(mark);
    const text = label(`${x} m`);
    text.position.set(x, 0.5, roadWidth_m / 2 + 0.9);
    scene.add(text);
  }
  for (let x = 0; x <= roadLength_m; x += 3) {
    const dash = new THREE.Mesh(new THREE.BoxGeometry(1.5, 0.004, 0.08), white);
    dash.position.set(x + 0.75, 0.004, 0);
    scene.add(dash);
  }
}
