// Landing page: loads the wasm client and draws each experiment's preview with the game's
// own renderer. The page works without it (the links are plain links); a failure only
// leaves the previews blank and says so in the console.

async function main() {
  try {
    // The server names the glue (its hashed name, server/src/views/layout.rs); the glue
    // finds its module beside it.
    const glue = document.getElementById("client-glue");
    const client = await import(glue ? glue.href : "/static/pkg/swarm_client.js");
    await client.default();
    client.draw_previews();
  } catch (error) {
    console.error("SwarmControl: drawing the previews failed", error);
  }
}

main();
