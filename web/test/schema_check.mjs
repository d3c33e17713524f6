// A small JSON Schema (draft-07 subset: type, properties, required) check, enough for the bridge's flat schemas.
// Returns a list of problems (empty: the value conforms). Extra fields are reported too: a channel must declare
// everything it sends, or a Foxglove plot cannot offer it.
export function checkSchema(schema, value, path = "") {
  const problems = [];
  const types = Array.isArray(schema.type) ? schema.type : [schema.type];
  const typeOk = types.some((t) =>
    t === "object" ? value !== null && typeof value === "object" && !Array.isArray(value)
    : t === "number" ? typeof value === "number"
    : t === "integer" ? Number.isInteger(value)
    : t === "string" ? typeof value === "string"
    : t === "null" ? value === null
    : t === "boolean" ? typeof value === "boolean"
    : false);
  if (!typeOk) return [`${path || "value"}: ${JSON.stringify(value)} is not ${types.join("|")}`];
  if (schema.minimum !== undefined && typeof value === "number" && value < schema.minimum) {
    problems.push(`${path}: ${value} < minimum ${schema.minimum}`);
  }
  if (types.includes("object") && value !== null && typeof value === "object") {
    for (const r of schema.required ?? []) if (!(r in value)) problems.push(`${path}.${r}: missing`);
    for (const [k, v] of Object.entries(value)) {
      const sub = schema.properties?.[k];
      if (!sub) problems.push(`${path}.${k}: not in the schema`);
      else problems.push(...checkSchema(sub, v, `${path}.${k}`));
    }
  }
  return problems;
}
