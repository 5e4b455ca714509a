//=============================================================================
// fixedpointlight.fx - D3D9's fixed-function lighting of one point light, per
// vertex, written as an effect with pointlight.fx's parameters: the test draws
// the Point Light Demo through it and compares with samples/point_light_grid.py,
// the same scene through the fixed-function pipeline.
//
// What fixed function computes (docs/behaviour.md §3.3): with D3DRS_LOCALVIEWER
// (default TRUE) the half vector H = normalize(L + V) toward the eye; the light's
// ambient, diffuse and specular all attenuated by 1/(a0 + a1 d + a2 d^2) inside
// Range; no specular where N.L <= 0; diffuse (ambient + diffuse, saturated) and
// specular (saturated) interpolated apart and added after the texture stages.
//=============================================================================

uniform extern float4x4 gWorld;
uniform extern float4x4 gWorldInvTrans;
uniform extern float4x4 gWVP;
uniform extern float3   gEyePosW;

uniform extern float4 gAmbientMtrl;
uniform extern float4 gDiffuseMtrl;
uniform extern float4 gSpecMtrl;
uniform extern float  gSpecPower;

uniform extern float4 gAmbientLight;
uniform extern float4 gDiffuseLight;
uniform extern float4 gSpecLight;
uniform extern float3 gLightPosW;
uniform extern float3 gAttenuation012;
uniform extern float  gRange = 1000.0f;

struct OutputVS
{
    float4 posH     : POSITION0;
    float4 diffuse  : COLOR0;
    float4 specular : COLOR1;
};

OutputVS FixedPointLightVS(float3 posL : POSITION0, float3 normalL : NORMAL0)
{
    OutputVS outVS = (OutputVS)0;

    float3 normalW = normalize(mul(float4(normalL, 0.0f), gWorldInvTrans).xyz);
    float3 posW    = mul(float4(posL, 1.0f), gWorld).xyz;

    float3 toLight = gLightPosW - posW;
    float d = length(toLight);
    float3 L = toLight / d;
    float att = d <= gRange ? 1.0f / (gAttenuation012.x + gAttenuation012.y * d + gAttenuation012.z * d * d) : 0.0f;

    float NdotL = dot(normalW, L);
    float3 H = normalize(L + normalize(gEyePosW - posW));
    float spec = NdotL > 0.0f ? pow(max(dot(normalW, H), 0.0f), gSpecPower) : 0.0f;

    float3 diffuse = att * ((gAmbientMtrl * gAmbientLight).rgb + max(NdotL, 0.0f) * (gDiffuseMtrl * gDiffuseLight).rgb);
    outVS.diffuse  = float4(diffuse, gDiffuseMtrl.a);
    outVS.specular = float4(att * spec * (gSpecMtrl * gSpecLight).rgb, 0.0f);

    outVS.posH = mul(float4(posL, 1.0f), gWVP);
    return outVS;
}

float4 FixedPointLightPS(float4 diffuse : COLOR0, float4 specular : COLOR1) : COLOR
{
    // COLOR0 and COLOR1 arrive saturated (vs_2_0 oD0/oD1): the specular add of fixed function
    return float4(diffuse.rgb + specular.rgb, diffuse.a);
}

technique PointLightTech
{
    pass P0
    {
        vertexShader = compile vs_2_0 FixedPointLightVS();
        pixelShader  = compile ps_2_0 FixedPointLightPS();
    }
}
