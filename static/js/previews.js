// Landing page: loads the wasm client and draws each experiment's preview with the game's
// own renderer. The page works without it (the links are plain links); a failure only
// leaves the previews blank and says so in the console.

async function main() {
  try {
    const client = await import("/static/pkg/swarm_client.js");
    await client.default();
    client.draw_previews();
  } catch (error) {
    console.error("SwarmControl: drawing the previews failed", error);
  }
}

main();
